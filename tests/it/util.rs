//! What the test modules share: the built binary (and a temporary folder to run it in), a
//! seeded generator, the small crop designs the kernel tests run on, and the checker a fast
//! form is compared with its slow twin by.

use std::fmt::Debug;

use assert_cmd::Command;
use holodesign::display::{Design, DesignSpec, Illumination};
use num_complex::{Complex32, Complex64};

/// The built `holodesign` binary, ready for arguments.
pub fn holodesign() -> Command {
    Command::cargo_bin("holodesign").expect("the holodesign binary is built")
}

/// A fresh temporary folder and the built binary set to run in it: relative paths in its
/// arguments name files in the folder, which lives as long as the returned `TempDir`.
pub fn holodesign_in_temp() -> (tempfile::TempDir, Command) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let mut cmd = holodesign();
    cmd.current_dir(dir.path());
    (dir, cmd)
}

/// Run `cmd`, which must refuse its input (exit status 2): its standard error.
pub fn refusal(cmd: &mut Command) -> String {
    let run = cmd.output().expect("the command runs");
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    stderr
}

/// The small plane-wave design the command tests run on: 160×120 px of 8 um, 2×2 hogels,
/// 5 px/deg (a validation of the occluders in seconds: 16 expected-intensity classes).
pub const SMALL_DESIGN: [&str; 8] = [
    "--pitch-um",
    "8",
    "--resolution",
    "160x120",
    "--hogels",
    "2x2",
    "--angular-sampling-ppd",
    "5",
];

/// The converging wave of the [`crop_design`] crops: d_F = 100 mm, at the far end of their
/// 5–100 mm scenes.
pub const CONVERGING: Illumination = Illumination::Spherical {
    focal_length_m: 0.1,
};

/// A cropped SLM for the kernel tests: `pixels` ("WxH") of 8 um in `hogels` ("MxN"), at
/// 532 nm, scenes 5–100 mm from the SLM, elemental images sampled at 6 px/deg. Only the
/// number of pixels is cut: the pitch, and with it the diffraction cone, the hogels' camera
/// geometry and every pixel's view, are those of the full 8 um panel; the coarse angular
/// sampling keeps the light fields (and the one-pixel-hogel ones) small.
pub fn crop_design(pixels: &str, hogels: &str, illumination: Illumination) -> Design {
    let (illumination, focal_length_mm) = match illumination {
        Illumination::Plane => ("plane", None),
        Illumination::Spherical { focal_length_m } => ("spherical", Some(focal_length_m * 1e3)),
    };
    Design::from_spec(&DesignSpec {
        pitch_um: Some(8.0),
        resolution: Some(pixels.into()),
        wavelength_nm: Some(vec![532.0]),
        illumination: Some(illumination.into()),
        focal_length_mm,
        hogels: Some(hogels.into()),
        depth_range_mm: Some(vec![5.0, 100.0]),
        angular_sampling_ppd: Some(6.0),
        ..DesignSpec::default()
    })
    .expect("the crop is a valid design")
}

/// The prototype's optics (11.22 um pixels, 515 nm, a wave converging at d_F = 225 mm, scenes
/// 5–400 mm) on a crop of 256×256 pixels in 16×16 hogels of 180 um, sampled at 6 px/deg: the
/// cone, the converging wave's angles and each hogel's geometry are the full panel's, on an
/// SLM small enough to reconstruct through the eye in seconds.
pub fn prototype_crop() -> Design {
    Design::from_spec(&DesignSpec {
        pitch_um: Some(11.22),
        resolution: Some("256x256".into()),
        wavelength_nm: Some(vec![515.0]),
        illumination: Some("spherical".into()),
        focal_length_mm: Some(225.0),
        hogels: Some("16x16".into()),
        depth_range_mm: Some(vec![5.0, 400.0]),
        angular_sampling_ppd: Some(6.0),
        ..DesignSpec::default()
    })
    .expect("the crop is a valid design")
}

/// SplitMix64: seeded, repeatable uniform numbers in [0, 1).
pub struct Rng(pub u64);

impl Rng {
    /// The next number in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// |a − b| / |b| (b = 0 counts as the smallest positive number).
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// One sample of a field or an image, as the twin checkers measure it.
pub trait Sample {
    /// |self|.
    fn magnitude(&self) -> f64;
    /// |self − other|.
    fn distance(&self, other: &Self) -> f64;
}

impl Sample for Complex64 {
    fn magnitude(&self) -> f64 {
        self.norm()
    }
    fn distance(&self, other: &Self) -> f64 {
        (self - other).norm()
    }
}

impl Sample for Complex32 {
    fn magnitude(&self) -> f64 {
        wide(self).norm()
    }
    fn distance(&self, other: &Self) -> f64 {
        (wide(self) - wide(other)).norm()
    }
}

/// A complex f32 in f64, so that a difference of two loses nothing.
fn wide(z: &Complex32) -> Complex64 {
    Complex64::new(z.re.into(), z.im.into())
}

impl Sample for f64 {
    fn magnitude(&self) -> f64 {
        self.abs()
    }
    fn distance(&self, other: &Self) -> f64 {
        (self - other).abs()
    }
}

impl Sample for f32 {
    fn magnitude(&self) -> f64 {
        f64::from(*self).abs()
    }
    fn distance(&self, other: &Self) -> f64 {
        (f64::from(*self) - f64::from(*other)).abs()
    }
}

/// The largest |a − b| over the peak of |b|: the error of a fast form against its twin, as a
/// fraction of the twin's peak (NaN if any sample is NaN). A `b` that is zero everywhere is an
/// error: a twin that says nothing cannot judge.
pub fn peak_error<T: Sample>(a: &[T], b: &[T]) -> f64 {
    assert_eq!(
        a.len(),
        b.len(),
        "the two forms give different numbers of samples"
    );
    let peak = b.iter().map(Sample::magnitude).fold(0.0, f64::max);
    assert!(peak > 0.0, "the twin is zero everywhere");
    a.iter().zip(b).map(|(x, y)| x.distance(y)).fold(0.0, worse) / peak
}

/// The RMS of a − b over the RMS of b.
pub fn rel_rms<T: Sample>(a: &[T], b: &[T]) -> f64 {
    assert_eq!(a.len(), b.len());
    let num: f64 = a.iter().zip(b).map(|(x, y)| x.distance(y).powi(2)).sum();
    let den: f64 = b.iter().map(|y| y.magnitude().powi(2)).sum();
    (num / den).sqrt()
}

/// The larger of two errors, NaN if either is: `f64::max` would drop a NaN.
fn worse(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The shared fast-against-slow checker: runs `fast` and `slow` on every case and requires,
/// of every sample, |fast − slow| ≤ `tol` × the peak of |slow| over that case's output. So
/// `tol` is a fraction of the slow form's peak, the same at every sample: 1e-9 means the fast
/// form is off by at most a billionth of the strongest sample anywhere (weak samples are not
/// judged by their own size). The outputs must have the same length, a NaN counts as over,
/// and a slow output that is zero everywhere is an error. A failure names the case, how many
/// samples are over and the worst error as a fraction of the peak. Each case's worst error
/// goes to standard error (shown with `--nocapture`); the worst over all cases is returned, so
/// that a test can also require twins that round differently not to be identical.
pub fn check_twin<C: Debug, T: Sample>(
    fast: impl Fn(&C) -> Vec<T>,
    slow: impl Fn(&C) -> Vec<T>,
    cases: impl IntoIterator<Item = C>,
    tol: f64,
) -> f64 {
    each_twin(fast, slow, cases, |case, a, b, peak| {
        let errors: Vec<f64> = a.iter().zip(b).map(|(x, y)| x.distance(y)).collect();
        let over = errors
            .iter()
            .filter(|&&e| e.is_nan() || e > tol * peak)
            .count();
        let worst = errors.iter().copied().fold(0.0, worse) / peak;
        assert!(
            over == 0,
            "{case:?}: {over} of {} samples over {tol:e} of the slow form's peak, worst {worst:e} of the peak",
            errors.len()
        );
        eprintln!("{case:?}: worst {worst:.2e} of the peak");
        worst
    })
}

/// [`check_twin`] for a test whose tolerance is a relative RMS: for every case, the RMS of
/// fast − slow over the RMS of slow is at most `tol` (a NaN fails; a slow output that is zero
/// everywhere is an error). For twins whose stated bound is on the field's energy rather than
/// on each sample. Returns the largest relative RMS over all cases.
pub fn check_twin_rms<C: Debug, T: Sample>(
    fast: impl Fn(&C) -> Vec<T>,
    slow: impl Fn(&C) -> Vec<T>,
    cases: impl IntoIterator<Item = C>,
    tol: f64,
) -> f64 {
    each_twin(fast, slow, cases, |case, a, b, _| {
        let error = rel_rms(a, b);
        assert!(
            error <= tol,
            "{case:?}: relative RMS {error:e} over {tol:e}"
        );
        eprintln!("{case:?}: relative RMS {error:.2e}");
        error
    })
}

/// Run both forms on every case, check that their outputs can be compared (the same length,
/// a slow output that is not zero everywhere) and `judge` each pair, given the slow output's
/// peak: the largest of the judgements.
fn each_twin<C: Debug, T: Sample>(
    fast: impl Fn(&C) -> Vec<T>,
    slow: impl Fn(&C) -> Vec<T>,
    cases: impl IntoIterator<Item = C>,
    judge: impl Fn(&C, &[T], &[T], f64) -> f64,
) -> f64 {
    let mut worst = 0.0f64;
    let mut count = 0;
    for case in cases {
        let (a, b) = (fast(&case), slow(&case));
        assert_eq!(
            a.len(),
            b.len(),
            "{case:?}: the fast form gives {} samples, the slow one {}",
            a.len(),
            b.len()
        );
        let peak = b.iter().map(Sample::magnitude).fold(0.0, f64::max);
        assert!(
            peak > 0.0,
            "{case:?}: the slow form is zero everywhere and cannot judge"
        );
        worst = worst.max(judge(&case, &a, &b, peak));
        count += 1;
    }
    assert!(count > 0, "no cases to check");
    worst
}
