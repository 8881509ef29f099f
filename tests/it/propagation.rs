//! Physics checks of `holodesign::propagation`: round trips, energy, the direct
//! Rayleigh–Sommerfeld twin, Gaussian beams (closed forms), the Fresnel transform against the
//! angular spectrum, the sampling rule, and errors. Grids are small (48–256 samples a side) so
//! that each test runs in well under a second in the dev profile; the brute-force twin is
//! O(N⁴) and runs on 48×48.

use std::f64::consts::PI;

use crate::util::{Rng, check_twin, check_twin_rms, rel_rms};
use holodesign::propagation::{
    self, AngularSpectrum, Fresnel, Grid, Padding, Propagation, PropagationError, Propagator,
    Pupil, ThinLens, direct, energy,
};
use num_complex::Complex64;
use proptest::prelude::*;

const UM: f64 = 1e-6;
const MM: f64 = 1e-3;
const NM: f64 = 1e-9;

/// Random amplitudes in [0, 1) and random phases: spectrum over the whole grid.
fn random_field(grid: &Grid, seed: u64) -> Vec<Complex64> {
    let mut rng = Rng(seed);
    (0..grid.len())
        .map(|_| Complex64::from_polar(rng.next(), 2.0 * PI * rng.next()))
        .collect()
}

/// A Gaussian beam at its waist: exp(−((x − x0)² + (y − y0)²)/w0²), centred at (x0, y0).
fn gaussian(grid: &Grid, w0: f64, x0: f64, y0: f64) -> Vec<Complex64> {
    (0..grid.len())
        .map(|o| {
            let (x, y) = (grid.x_m(o % grid.nx) - x0, grid.y_m(o / grid.nx) - y0);
            Complex64::new((-(x * x + y * y) / (w0 * w0)).exp(), 0.0)
        })
        .collect()
}

/// A sum of plane waves at the grid frequencies (kx, ky)/(N·Δx) with random complex
/// amplitudes: a field whose DFT is exactly those lines.
fn plane_waves(grid: &Grid, waves: &[(i64, i64, Complex64)]) -> Vec<Complex64> {
    (0..grid.len())
        .map(|o| {
            let (i, j) = ((o % grid.nx) as f64, (o / grid.nx) as f64);
            waves
                .iter()
                .map(|&(kx, ky, a)| {
                    let phase = 2.0
                        * PI
                        * (kx as f64 * i / grid.nx as f64 + ky as f64 * j / grid.ny as f64);
                    a * Complex64::from_polar(1.0, phase)
                })
                .sum()
        })
        .collect()
}

/// The 1/e² intensity radius along x from the second moment: w = 2·sqrt(Σx²|u|² / Σ|u|²),
/// exact for a Gaussian.
fn radius_x(grid: &Grid, u: &[Complex64]) -> f64 {
    let (mut m0, mut m1, mut m2) = (0.0, 0.0, 0.0);
    for (o, v) in u.iter().enumerate() {
        let x = grid.x_m(o % grid.nx);
        let p = v.norm_sqr();
        m0 += p;
        m1 += p * x;
        m2 += p * x * x;
    }
    2.0 * (m2 / m0 - (m1 / m0).powi(2)).sqrt()
}

fn setup(grid: Grid, wavelength_m: f64, distance_m: f64) -> Propagation {
    Propagation {
        grid,
        wavelength_m,
        distance_m,
    }
}

/// Without padding, a random field (spectrum over the whole grid) comes back after +z then
/// −z wherever the band limit lies beyond Nyquist: at 10 mm on a 128×96, 8 um grid at
/// 532 nm the limits are 96/mm and 72/mm, Nyquist 62.5/mm. With padding a Gaussian well
/// inside the window comes back. Tolerance 1e-6 relative rms (the brief's); four FFTs in f64
/// lose about 1e-15, so anything above 1e-12 would be a bug.
#[test]
fn forward_then_back_returns_the_field() {
    let grid = Grid {
        nx: 128,
        ny: 96,
        pitch_m: 8.0 * UM,
    };
    let u = random_field(&grid, 1);
    for z in [10.0 * MM, -10.0 * MM, 3.0 * MM] {
        let there = AngularSpectrum::new(&setup(grid, 532.0 * NM, z), Padding::None).unwrap();
        let back = AngularSpectrum::new(&setup(grid, 532.0 * NM, -z), Padding::None).unwrap();
        let limits = there.band_limit_per_m();
        assert!(limits.iter().all(|&f| f > 1.0 / (2.0 * grid.pitch_m)));
        let v = back.propagate(&there.propagate(&u).unwrap()).unwrap();
        let err = rel_rms(&v, &u);
        assert!(err < 1e-12, "z = {z}: round trip off by {err:e}");
        assert!(
            rel_rms(&there.propagate(&u).unwrap(), &u) > 0.1,
            "z = {z}: nothing happened"
        );
    }
    // Padded, a Gaussian of 1/e² radius 80 um (90 um after 20 mm) in a 1 × 0.77 mm window.
    let g = gaussian(&grid, 80.0 * UM, 40.0 * UM, -24.0 * UM);
    let there = AngularSpectrum::new(&setup(grid, 532.0 * NM, 20.0 * MM), Padding::Double).unwrap();
    let back = AngularSpectrum::new(&setup(grid, 532.0 * NM, -20.0 * MM), Padding::Double).unwrap();
    let mut v = g.clone();
    let mut s1 = there.scratch();
    let mut s2 = back.scratch_single_thread();
    there.propagate_with_scratch(&mut v, &mut s1).unwrap();
    back.propagate_with_scratch(&mut v, &mut s2).unwrap();
    let err = rel_rms(&v, &g);
    assert!(err < 1e-6, "padded round trip off by {err:e}");
}

/// The naive twin of the angular spectrum: the zero-padded field's DFT summed directly,
/// times H from eq. 5 and the band limit evaluated at every frequency from `fftfreq`'s
/// formula (no folding), the inverse DFT summed directly, cropped.
fn naive_asm(p: &Propagation, padding: Padding, u: &[Complex64]) -> Vec<Complex64> {
    let g = p.grid;
    let (mx, my) = match padding {
        Padding::Double => (2 * g.nx, 2 * g.ny),
        Padding::None => (g.nx, g.ny),
    };
    let freq = |k: usize, m: usize| {
        let k = if k < m.div_ceil(2) {
            k as f64
        } else {
            k as f64 - m as f64
        };
        k / (m as f64 * g.pitch_m)
    };
    let (lambda, z) = (p.wavelength_m, p.distance_m);
    let limit = |m: usize| {
        let df = 1.0 / (m as f64 * g.pitch_m);
        1.0 / (lambda * ((2.0 * df * z).powi(2) + 1.0).sqrt())
    };
    let dft = |a: &[Complex64], w: usize, h: usize, sign: f64| -> Vec<Complex64> {
        (0..w * h)
            .map(|o| {
                let (kx, ky) = (o % w, o / w);
                let mut sum = Complex64::default();
                for (q, v) in a.iter().enumerate() {
                    let (x, y) = (q % w, q / w);
                    let t = (kx * x % w) as f64 / w as f64 + (ky * y % h) as f64 / h as f64;
                    sum += v * Complex64::from_polar(1.0, sign * 2.0 * PI * t);
                }
                sum
            })
            .collect()
    };
    let mut padded = vec![Complex64::default(); mx * my];
    for j in 0..g.ny {
        padded[j * mx..j * mx + g.nx].copy_from_slice(&u[j * g.nx..(j + 1) * g.nx]);
    }
    let mut spectrum = dft(&padded, mx, my, -1.0);
    for (o, v) in spectrum.iter_mut().enumerate() {
        let (fx, fy) = (freq(o % mx, mx), freq(o / mx, my));
        let arg = 1.0 / (lambda * lambda) - fx * fx - fy * fy;
        *v *= if arg > 0.0 && fx.abs() < limit(mx) && fy.abs() < limit(my) {
            Complex64::from_polar(1.0 / (mx * my) as f64, 2.0 * PI * z * arg.sqrt())
        } else {
            Complex64::default()
        };
    }
    let back = dft(&spectrum, mx, my, 1.0);
    (0..g.len())
        .map(|o| back[(o / g.nx) * mx + o % g.nx])
        .collect()
}

/// The fast angular spectrum against its naive twin on small grids whose sides are not
/// multiples of the tile size (odd, prime, smaller than a tile, an odd number of tiles), both
/// paddings, both signs,
/// at distances where the band limit cuts and where it does not. Random fields, so every
/// frequency is exercised. Tolerance 1e-10 relative rms: both are exact DFTs in f64; the
/// naive sums lose ~1e-13.
#[test]
fn angular_spectrum_matches_its_naive_twin_on_odd_grids() {
    let cases = [
        (13, 7, Padding::Double, 3.0 * MM),
        (21, 10, Padding::None, -2.0 * MM),
        (9, 17, Padding::None, 40.0 * MM),
        (5, 3, Padding::Double, -30.0 * MM),
        (24, 16, Padding::Double, 0.0),
        // An odd number of strips of columns (40 columns), and a single strip.
        (20, 6, Padding::Double, 5.0 * MM),
        (8, 9, Padding::None, 1.0 * MM),
    ];
    let setup_of = |&(nx, ny, _, z): &(usize, usize, Padding, f64)| {
        let grid = Grid {
            nx,
            ny,
            pitch_m: 8.0 * UM,
        };
        (
            setup(grid, 532.0 * NM, z),
            random_field(&grid, (nx * ny) as u64),
        )
    };
    check_twin_rms(
        |case| {
            let (p, u) = setup_of(case);
            AngularSpectrum::new(&p, case.2)
                .unwrap()
                .propagate(&u)
                .unwrap()
        },
        |case| {
            let (p, u) = setup_of(case);
            naive_asm(&p, case.2, &u)
        },
        cases,
        1e-10,
    );
}

/// The Fresnel transform against its formula summed directly (Goodman's eq. 4-17 on the
/// centred grids), on odd and even, square and rectangular grids, both signs. Tolerance 1e-10.
#[test]
fn fresnel_matches_its_formula_summed_directly() {
    let setup_of = |&(nx, ny, z): &(usize, usize, f64)| {
        let grid = Grid {
            nx,
            ny,
            pitch_m: 8.0 * UM,
        };
        (setup(grid, 633.0 * NM, z), random_field(&grid, 11))
    };
    check_twin_rms(
        |case| {
            let (p, u) = setup_of(case);
            Fresnel::new(&p).unwrap().transform(&u).unwrap()
        },
        |case| {
            let (p, u) = setup_of(case);
            let (grid, z) = (p.grid, p.distance_m);
            let out = Fresnel::new(&p).unwrap().output_grid();
            let (lambda, k) = (p.wavelength_m, 2.0 * PI / p.wavelength_m);
            (0..out.len())
                .map(|o| {
                    let (x, y) = (out.x_m(o % out.nx), out.y_m(o / out.nx));
                    let sum: Complex64 = u
                        .iter()
                        .enumerate()
                        .map(|(q, v)| {
                            let (xi, eta) = (grid.x_m(q % grid.nx), grid.y_m(q / grid.nx));
                            let phase = PI * (xi * xi + eta * eta) / (lambda * z)
                                - 2.0 * PI * (x * xi + y * eta) / (lambda * z);
                            v * Complex64::from_polar(1.0, phase)
                        })
                        .sum();
                    sum * Complex64::from_polar(1.0, k * z + PI * (x * x + y * y) / (lambda * z))
                        / Complex64::new(0.0, lambda * z)
                        * grid.pitch_m
                        * grid.pitch_m
                })
                .collect()
        },
        [(15, 9, 20.0 * MM), (8, 8, -5.0 * MM), (6, 11, 7.0 * MM)],
        1e-10,
    );
}

/// The scratch forms give the same result as the allocating form, whatever their split, and a
/// scratch from another plan is resized rather than misused.
#[test]
fn scratch_forms_agree_with_the_allocating_form() {
    let grid = Grid {
        nx: 64,
        ny: 40,
        pitch_m: 6.4 * UM,
    };
    let u = random_field(&grid, 7);
    let plan = |padding| AngularSpectrum::new(&setup(grid, 515.0 * NM, 2.0 * MM), padding).unwrap();
    let other = AngularSpectrum::new(
        &setup(
            Grid {
                nx: 16,
                ny: 8,
                pitch_m: 1.0 * UM,
            },
            515.0 * NM,
            1.0 * MM,
        ),
        Padding::None,
    )
    .unwrap();
    let cases = [Padding::None, Padding::Double]
        .into_iter()
        .flat_map(|padding| {
            ["scratch", "single-thread scratch", "another plan's scratch"].map(|s| (padding, s))
        });
    // Bit for bit: tolerance zero.
    check_twin(
        |&(padding, scratch)| {
            let plan = plan(padding);
            let mut scratch = match scratch {
                "scratch" => plan.scratch(),
                "single-thread scratch" => plan.scratch_single_thread(),
                _ => other.scratch(),
            };
            let mut v = u.clone();
            plan.propagate_with_scratch(&mut v, &mut scratch).unwrap();
            v
        },
        |&(padding, _)| plan(padding).propagate(&u).unwrap(),
        cases,
        0.0,
    );
}

/// Energy Σ|u|²Δx² is conserved for a field whose spectrum lies inside the band limit
/// (Parseval, with |H| = 1 there): 40 random plane waves at grid frequencies inside the band
/// on a 96×64 grid without padding, beyond the critical distance where the band limit cuts
/// the grid's spectrum. Tolerance 1e-12 relative: only rounding in the FFTs (~1e-15) differs.
/// With padding, a Gaussian well inside the window loses only what leaves the window
/// (exp(−2·(240/38)²) of it): tolerance 1e-9.
#[test]
fn energy_is_conserved_for_band_limited_content() {
    let grid = Grid {
        nx: 96,
        ny: 64,
        pitch_m: 8.0 * UM,
    };
    let p = setup(grid, 633.0 * NM, 40.0 * MM);
    assert!(p.distance_m > p.critical_distance_m());
    let plan = AngularSpectrum::new(&p, Padding::None).unwrap();
    let [fx, fy] = plan.band_limit_per_m();
    let (kx_max, ky_max) = (
        (fx * grid.nx as f64 * grid.pitch_m) as i64,
        (fy * grid.ny as f64 * grid.pitch_m) as i64,
    );
    assert!(
        kx_max < grid.nx as i64 / 2 && ky_max < grid.ny as i64 / 2,
        "the band limit cuts"
    );
    let mut rng = Rng(3);
    let waves: Vec<_> = (0..40)
        .map(|_| {
            let mut k = |m: i64| (rng.next() * (2 * m - 1) as f64) as i64 - (m - 1);
            (
                k(kx_max),
                k(ky_max),
                Complex64::new(rng.next() - 0.5, rng.next() - 0.5),
            )
        })
        .collect();
    let u = plane_waves(&grid, &waves);
    let v = plan.propagate(&u).unwrap();
    let (e0, e1) = (energy(&u, grid.pitch_m), energy(&v, grid.pitch_m));
    assert!(((e1 - e0) / e0).abs() < 1e-12, "{e0} -> {e1}");
    // The same field's energy is not conserved when the band limit removes part of it.
    let cut = AngularSpectrum::new(&setup(grid, 633.0 * NM, 400.0 * MM), Padding::None).unwrap();
    let e2 = energy(&cut.propagate(&u).unwrap(), grid.pitch_m);
    assert!(e2 < 0.99 * e0, "the band limit at 400 mm removes energy");

    let grid = Grid {
        nx: 128,
        ny: 128,
        pitch_m: 4.0 * UM,
    };
    let g = gaussian(&grid, 30.0 * UM, 0.0, 0.0);
    let plan = AngularSpectrum::new(&setup(grid, 633.0 * NM, 3.0 * MM), Padding::Double).unwrap();
    let (e0, e1) = (
        energy(&g, grid.pitch_m),
        energy(&plan.propagate(&g).unwrap(), grid.pitch_m),
    );
    assert!(((e1 - e0) / e0).abs() < 1e-9, "{e0} -> {e1}");
}

/// The direct Rayleigh–Sommerfeld twin against the paraxial Gaussian beam in closed form,
/// u = (w0/w)·exp(−r²/w²)·exp(i(kz + kr²/(2R) − atan(z/zR))): on 48×48 at 1 um, 500 nm,
/// w0 = 4 um, z = 120 um. Tolerance 5e-3 relative rms: the closed form is paraxial and the
/// beam's divergence θ0 = λ/(πw0) = 0.04 makes the non-paraxial terms of order θ0² ≈ 1.6e-3.
#[test]
fn rayleigh_sommerfeld_twin_matches_the_gaussian_beam() {
    let grid = Grid {
        nx: 48,
        ny: 48,
        pitch_m: 1.0 * UM,
    };
    let (lambda, w0, z) = (500.0 * NM, 4.0 * UM, 120.0 * UM);
    let rs = direct::rayleigh_sommerfeld(&setup(grid, lambda, z), &gaussian(&grid, w0, 0.0, 0.0))
        .unwrap();
    let (k, zr) = (2.0 * PI / lambda, PI * w0 * w0 / lambda);
    let w = w0 * (1.0 + (z / zr).powi(2)).sqrt();
    let r_curv = z * (1.0 + (zr / z).powi(2));
    let closed: Vec<Complex64> = (0..grid.len())
        .map(|o| {
            let (x, y) = (grid.x_m(o % grid.nx), grid.y_m(o / grid.nx));
            let r2 = x * x + y * y;
            Complex64::from_polar(
                w0 / w * (-r2 / (w * w)).exp(),
                k * z + k * r2 / (2.0 * r_curv) - (z / zr).atan(),
            )
        })
        .collect();
    let err = rel_rms(&rs, &closed);
    assert!(err < 5e-3, "RS twin vs Gaussian beam: {err:e}");
}

/// The band-limited angular spectrum against the direct Rayleigh–Sommerfeld sum, both ways,
/// on the twin's 48×48 grid (1 um, 500 nm, z = +120 um and −150 um, padded ×2; an off-axis
/// Gaussian so that nothing is symmetric by accident). Both are exact scalar theories (the
/// angular spectrum's exp(i·kz·z) is the Fourier transform of the RS kernel) and differ only
/// by sampling: the sum is a Riemann sum, exact (Poisson summation) while the kernel's chirp
/// exp(ikr) is sampled below Nyquist wherever source and output both matter, and the
/// Gaussian's spectrum is negligible at Nyquist. Measured 2.5e-13; tolerance 1e-9. (Nearer,
/// at 60 um, the chirp's local frequency ρ/(λr) passes 1/(2Δx) within the beam and the sum
/// itself aliases: 6e-2. That is the twin's limit, not the angular spectrum's.)
#[test]
fn angular_spectrum_agrees_with_direct_rayleigh_sommerfeld() {
    let grid = Grid {
        nx: 48,
        ny: 48,
        pitch_m: 1.0 * UM,
    };
    let u = gaussian(&grid, 4.0 * UM, 3.0 * UM, -2.0 * UM);
    check_twin_rms(
        |&z| {
            AngularSpectrum::new(&setup(grid, 500.0 * NM, z), Padding::Double)
                .unwrap()
                .propagate(&u)
                .unwrap()
        },
        |&z| direct::rayleigh_sommerfeld(&setup(grid, 500.0 * NM, z), &u).unwrap(),
        [120.0 * UM, -150.0 * UM],
        1e-9,
    );
}

/// A Gaussian beam's 1/e² radius after z matches w(z) = w0·sqrt(1 + (z/zR)²), forward and
/// back: 128×128 at 4 um, 633 nm, w0 = 20 um (zR = 1.99 mm), z up to 1.5·zR (below the
/// critical distance, 3.2 mm), padded. Tolerance 1e-3 relative: the angular spectrum is exact
/// and the formula paraxial, off by terms of order θ0² = (λ/πw0)² = 1e-4; the second moment
/// of the sampled beam is exact to far better than that.
#[test]
fn gaussian_beam_radius_follows_w_of_z() {
    let grid = Grid {
        nx: 128,
        ny: 128,
        pitch_m: 4.0 * UM,
    };
    let (lambda, w0) = (633.0 * NM, 20.0 * UM);
    let zr = PI * w0 * w0 / lambda;
    let u = gaussian(&grid, w0, 0.0, 0.0);
    assert!((radius_x(&grid, &u) - w0).abs() / w0 < 1e-9);
    for z in [0.5 * zr, zr, 1.5 * zr, -zr] {
        let v = AngularSpectrum::new(&setup(grid, lambda, z), Padding::Double)
            .unwrap()
            .propagate(&u)
            .unwrap();
        let expected = w0 * (1.0 + (z / zr).powi(2)).sqrt();
        let w = radius_x(&grid, &v);
        assert!(
            (w - expected).abs() / expected < 1e-3,
            "z = {z}: w = {w}, expected {expected}"
        );
    }
}

/// A Gaussian beam through a thin lens comes to the focus the ABCD law gives: q0 = i·zR at the
/// lens, 1/q1 = 1/q0 − 1/f, q2 = q1 + d, w² = −λ/(π·Im(1/q2)). 256×256 at 4 um, 500 nm,
/// w0 = 200 um, f = 20 mm, observed at d = f (w ≈ 15.9 um) and at d = f/2. Tolerance 1e-2:
/// the beam is paraxial (NA 0.01) and the focal spot is four samples wide, which its second
/// moment resolves to well under 1 %. A lens of the wrong sign would give 1.5 mm.
#[test]
fn thin_lens_focuses_a_gaussian_beam_where_abcd_says() {
    let grid = Grid {
        nx: 256,
        ny: 256,
        pitch_m: 4.0 * UM,
    };
    let (lambda, w0, f) = (500.0 * NM, 200.0 * UM, 20.0 * MM);
    let mut u = gaussian(&grid, w0, 0.0, 0.0);
    ThinLens { focal_length_m: f }
        .apply(&mut u, &grid, lambda)
        .unwrap();
    let q0 = Complex64::new(0.0, PI * w0 * w0 / lambda);
    for d in [f, f / 2.0] {
        let q2 = 1.0 / (1.0 / q0 - 1.0 / f) + d;
        let expected = (-lambda / (PI * (1.0 / q2).im)).sqrt();
        let v = AngularSpectrum::new(&setup(grid, lambda, d), Padding::Double)
            .unwrap()
            .propagate(&u)
            .unwrap();
        let w = radius_x(&grid, &v);
        assert!(
            (w - expected).abs() / expected < 1e-2,
            "d = {d}: w = {w}, expected {expected}"
        );
    }
    let t = ThinLens { focal_length_m: f }
        .transmittance(&grid, lambda)
        .unwrap();
    let (x, i) = (grid.x_m(200), 200 + grid.nx * (grid.ny / 2));
    let expected = Complex64::from_polar(1.0, -PI * x * x / (lambda * f));
    assert!((t[i] - expected).norm() < 1e-12);
}

/// The single-FFT Fresnel transform against the angular spectrum where both are valid: at the
/// critical distance z_c = N·Δx²/λ (128 samples at 4 um, 500 nm: 4.096 mm), where the
/// Fresnel output pitch equals Δx, on the full grid, forward and back; at 2·z_c (output pitch
/// 2Δx) on the ASM's even samples of the central half; and for a 128×64 source, whose square
/// padding must keep it on its axis. A Gaussian with w0 = 30 um: θ0 = 0.005, so the Fresnel
/// (paraxial) phase error k·z·θ0⁴/8 is about 5e-6 rad and its amplitude error of order
/// θ0² = 3e-5. Tolerance 1e-4 relative rms. Energy: Σ|U|²·Δx_out² within 1e-12.
#[test]
fn fresnel_agrees_with_the_angular_spectrum_where_both_are_valid() {
    let grid = Grid {
        nx: 128,
        ny: 128,
        pitch_m: 4.0 * UM,
    };
    let lambda = 500.0 * NM;
    let zc = propagation::critical_distance_m(&grid, lambda);
    assert!((zc - 4.096 * MM).abs() < 1e-12);
    let u = gaussian(&grid, 30.0 * UM, 12.0 * UM, -8.0 * UM);
    for z in [zc, -zc] {
        let p = setup(grid, lambda, z);
        let fresnel = Fresnel::new(&p).unwrap();
        assert!((fresnel.output_grid().pitch_m - grid.pitch_m).abs() < 1e-18);
        let fr = fresnel.transform(&u).unwrap();
        let asm = AngularSpectrum::new(&p, Padding::Double)
            .unwrap()
            .propagate(&u)
            .unwrap();
        let err = rel_rms(&fr, &asm);
        assert!(err < 1e-4, "z = {z}: Fresnel vs ASM {err:e}");
        let e = energy(&fr, fresnel.output_grid().pitch_m) / energy(&u, grid.pitch_m);
        assert!((e - 1.0).abs() < 1e-12, "Fresnel energy ratio {e}");
    }
    let p = setup(grid, lambda, 2.0 * zc);
    let fresnel = Fresnel::new(&p).unwrap();
    let out = fresnel.output_grid();
    assert!((out.pitch_m - 2.0 * grid.pitch_m).abs() < 1e-18);
    let fr = fresnel.transform(&u).unwrap();
    let asm = AngularSpectrum::new(&p, Padding::Double)
        .unwrap()
        .propagate(&u)
        .unwrap();
    let c = grid.nx / 2;
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for by in c / 2..3 * c / 2 {
        for bx in c / 2..3 * c / 2 {
            a.push(fr[by * out.nx + bx]);
            b.push(asm[(2 * by - c) * grid.nx + 2 * bx - c]);
        }
    }
    let err = rel_rms(&a, &b);
    assert!(err < 1e-4, "2·z_c: Fresnel vs ASM {err:e}");

    // A 128×64 source: N = 128, output row b is the ASM's row b − 32.
    let rect = Grid {
        nx: 128,
        ny: 64,
        pitch_m: 4.0 * UM,
    };
    let u = gaussian(&rect, 30.0 * UM, 12.0 * UM, -8.0 * UM);
    let p = setup(rect, lambda, zc);
    let fresnel = Fresnel::new(&p).unwrap();
    assert_eq!(
        (fresnel.output_grid().nx, fresnel.output_grid().ny),
        (128, 128)
    );
    let fr = fresnel.transform(&u).unwrap();
    let asm = AngularSpectrum::new(&p, Padding::Double)
        .unwrap()
        .propagate(&u)
        .unwrap();
    let err = rel_rms(&fr[32 * 128..96 * 128], &asm);
    assert!(err < 1e-4, "128x64: Fresnel vs ASM {err:e}");
}

/// The sampling rule: the angular spectrum up to z_c = N·Δx²/λ (N the longer side), the
/// Fresnel transform beyond, for either sign; `propagate` reports what it used.
#[test]
fn the_method_chooser_follows_the_sampling_rule() {
    let slm = Grid {
        nx: 2048,
        ny: 2048,
        pitch_m: 8.0 * UM,
    };
    let zc = propagation::critical_distance_m(&slm, 532.0 * NM);
    assert!((zc - 2048.0 * 64e-12 / 532e-9).abs() < 1e-15, "{zc}");
    let choose = |g: Grid, z: f64| propagation::choose_method(&setup(g, 532.0 * NM, z)).unwrap();
    assert_eq!(choose(slm, 50.0 * MM), Propagator::AngularSpectrum);
    assert_eq!(choose(slm, -50.0 * MM), Propagator::AngularSpectrum);
    assert_eq!(choose(slm, zc), Propagator::AngularSpectrum);
    assert_eq!(choose(slm, 0.0), Propagator::AngularSpectrum);
    assert_eq!(choose(slm, zc * 1.001), Propagator::Fresnel);
    assert_eq!(choose(slm, -0.5), Propagator::Fresnel);
    // The longer side counts: 2048×1024 has the same z_c as 2048×2048.
    let wide = Grid { ny: 1024, ..slm };
    assert_eq!(choose(wide, zc * 0.999), Propagator::AngularSpectrum);
    assert_eq!(choose(wide, zc * 1.001), Propagator::Fresnel);
    assert_eq!(
        Propagator::AngularSpectrum.to_string(),
        "band-limited angular spectrum"
    );
    assert_eq!(Propagator::Fresnel.to_string(), "single-FFT Fresnel");

    let small = Grid {
        nx: 64,
        ny: 64,
        pitch_m: 8.0 * UM,
    };
    let u = gaussian(&small, 60.0 * UM, 0.0, 0.0);
    let zc = propagation::critical_distance_m(&small, 532.0 * NM);
    let near = propagation::propagate(&setup(small, 532.0 * NM, 0.5 * zc), &u).unwrap();
    assert_eq!(near.method, Propagator::AngularSpectrum);
    assert_eq!(near.grid, small);
    let far = propagation::propagate(&setup(small, 532.0 * NM, 3.0 * zc), &u).unwrap();
    assert_eq!(far.method, Propagator::Fresnel);
    assert!((far.grid.pitch_m - 3.0 * small.pitch_m).abs() < 1e-15);
    assert_eq!(far.field.len(), 64 * 64);
}

/// The pupil: its area is π·D²/4 to within its rim's samples, its centroid is its centre,
/// and it zeroes the field outside; energy is Σ|u|²·Δx².
#[test]
fn pupil_and_energy() {
    let grid = Grid {
        nx: 64,
        ny: 48,
        pitch_m: 2.0 * UM,
    };
    let pupil = Pupil {
        diameter_m: 40.0 * UM,
        centre_x_m: 10.0 * UM,
        centre_y_m: -6.0 * UM,
    };
    let mask = pupil.mask(&grid).unwrap();
    let area = mask.iter().sum::<f64>() * grid.pitch_m * grid.pitch_m;
    let exact = PI * (20.0 * UM) * (20.0 * UM);
    // The rim's samples: a perimeter of πD/Δx ≈ 63 samples, a fraction of them either way.
    assert!((area - exact).abs() / exact < 0.04, "{area} vs {exact}");
    let (mut cx, mut cy, mut n) = (0.0, 0.0, 0.0);
    for (o, m) in mask.iter().enumerate() {
        cx += m * grid.x_m(o % grid.nx);
        cy += m * grid.y_m(o / grid.nx);
        n += m;
    }
    assert!((cx / n - 10.0 * UM).abs() < 1e-12 && (cy / n + 6.0 * UM).abs() < 1e-12);
    let mut u = vec![Complex64::new(1.0, 1.0); grid.len()];
    pupil.apply(&mut u, &grid).unwrap();
    let e = energy(&u, grid.pitch_m);
    assert!((e - 2.0 * area).abs() < 1e-20, "{e} vs {}", 2.0 * area);
    assert!(
        Pupil::on_axis(4.0 * UM).contains(2.0 * UM, 0.0),
        "the rim is inside"
    );
}

fn message(e: PropagationError) -> String {
    e.to_string()
}

/// Bad input is refused with an error naming the field.
#[test]
fn bad_input_names_the_field() {
    let grid = Grid {
        nx: 8,
        ny: 8,
        pitch_m: 8.0 * UM,
    };
    let ok = setup(grid, 532.0 * NM, 1.0 * MM);
    let asm = |p: Propagation| {
        AngularSpectrum::new(&p, Padding::Double)
            .map(|_| ())
            .unwrap_err()
    };
    let cases = [
        (
            asm(Propagation {
                grid: Grid {
                    pitch_m: 0.0,
                    ..grid
                },
                ..ok
            }),
            "pitch_m",
        ),
        (
            asm(Propagation {
                grid: Grid {
                    pitch_m: -1.0,
                    ..grid
                },
                ..ok
            }),
            "pitch_m",
        ),
        (
            asm(Propagation {
                grid: Grid {
                    pitch_m: f64::NAN,
                    ..grid
                },
                ..ok
            }),
            "pitch_m",
        ),
        (
            asm(Propagation {
                wavelength_m: 0.0,
                ..ok
            }),
            "wavelength_m",
        ),
        (
            asm(Propagation {
                wavelength_m: -532e-9,
                ..ok
            }),
            "wavelength_m",
        ),
        (
            asm(Propagation {
                distance_m: f64::INFINITY,
                ..ok
            }),
            "distance_m",
        ),
        (
            asm(Propagation {
                grid: Grid { nx: 0, ..grid },
                ..ok
            }),
            "nx",
        ),
        (
            asm(Propagation {
                grid: Grid { ny: 0, ..grid },
                ..ok
            }),
            "ny",
        ),
        (
            asm(Propagation {
                grid: Grid {
                    nx: usize::MAX / 2,
                    ..grid
                },
                ..ok
            }),
            "too large",
        ),
        (
            Fresnel::new(&Propagation {
                distance_m: 0.0,
                ..ok
            })
            .map(|_| ())
            .unwrap_err(),
            "distance_m",
        ),
        (
            AngularSpectrum::new(&ok, Padding::None)
                .unwrap()
                .propagate(&[Complex64::default(); 63])
                .unwrap_err(),
            "field: 63 samples do not fill the 8x8 grid (64 expected)",
        ),
        (
            Fresnel::new(&ok)
                .unwrap()
                .transform(&[Complex64::default(); 65])
                .unwrap_err(),
            "field",
        ),
        (
            propagation::propagate(&ok, &[Complex64::default(); 3]).unwrap_err(),
            "field",
        ),
        (
            ThinLens {
                focal_length_m: 0.0,
            }
            .transmittance(&grid, 532e-9)
            .unwrap_err(),
            "focal_length_m",
        ),
        (
            ThinLens {
                focal_length_m: 0.1,
            }
            .transmittance(&grid, 0.0)
            .unwrap_err(),
            "wavelength_m",
        ),
        (Pupil::on_axis(0.0).mask(&grid).unwrap_err(), "diameter_m"),
        (
            Pupil {
                centre_x_m: f64::NAN,
                ..Pupil::on_axis(1e-3)
            }
            .mask(&grid)
            .unwrap_err(),
            "centre_x_m",
        ),
        (
            direct::rayleigh_sommerfeld(&ok, &[Complex64::default(); 2]).unwrap_err(),
            "field",
        ),
    ];
    for (err, needle) in cases {
        let m = message(err);
        assert!(m.contains(needle), "{m:?} does not name {needle:?}");
    }
    let mut out = vec![Complex64::default(); 3];
    let fresnel = Fresnel::new(&ok).unwrap();
    let e = fresnel
        .transform_with_scratch(
            &[Complex64::default(); 64],
            &mut out,
            &mut fresnel.scratch(),
        )
        .unwrap_err();
    assert!(message(e).starts_with("out:"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Energy conservation and the round trip for random band-limited content: up to 12 plane
    /// waves at grid frequencies inside the band limit, random grid sides, pitch, wavelength
    /// and signed distance, no padding. Both hold to rounding (1e-11 relative).
    #[test]
    fn band_limited_fields_keep_their_energy_and_come_back(
        nx in 16usize..72, ny in 16usize..72, pitch_um in 2.0f64..12.0,
        wavelength_nm in 400.0f64..700.0, z_mm in -60.0f64..60.0, seed in any::<u64>(),
        count in 1usize..12,
    ) {
        let grid = Grid { nx, ny, pitch_m: pitch_um * UM };
        let p = setup(grid, wavelength_nm * NM, z_mm * MM);
        let there = AngularSpectrum::new(&p, Padding::None).unwrap();
        let reverse = Propagation { distance_m: -p.distance_m, ..p };
        let back = AngularSpectrum::new(&reverse, Padding::None).unwrap();
        let [fx, fy] = there.band_limit_per_m();
        // Strictly inside the band limit, the propagating circle and Nyquist.
        let inside = |kx: i64, ky: i64| {
            let f = kx as f64 / (nx as f64 * grid.pitch_m);
            let g = ky as f64 / (ny as f64 * grid.pitch_m);
            f.abs() < fx && g.abs() < fy && f * f + g * g < 1.0 / p.wavelength_m.powi(2)
                && 2 * kx.abs() < nx as i64 && 2 * ky.abs() < ny as i64
        };
        let mut rng = Rng(seed);
        let mut waves = Vec::new();
        while waves.len() < count {
            let kx = (rng.next() * nx as f64) as i64 - nx as i64 / 2;
            let ky = (rng.next() * ny as f64) as i64 - ny as i64 / 2;
            if inside(kx, ky) {
                waves.push((kx, ky, Complex64::new(rng.next() - 0.5, rng.next() - 0.5)));
            }
        }
        let u = plane_waves(&grid, &waves);
        let v = there.propagate(&u).unwrap();
        let (e0, e1) = (energy(&u, grid.pitch_m), energy(&v, grid.pitch_m));
        prop_assert!(((e1 - e0) / e0).abs() < 1e-11, "{} -> {}", e0, e1);
        let w = back.propagate(&v).unwrap();
        prop_assert!(rel_rms(&w, &u) < 1e-11);
    }
}
