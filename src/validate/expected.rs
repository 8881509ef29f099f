//! A candidate's expected intensity: what the eye sees of its hologram averaged over the
//! diffuse surface's random phases, computed with the candidate's own kernel
//! (`shared/VALIDATION.md`, sec. 2).
//!
//! With independent phases the cross terms between light-field samples average out:
//! E[I] = Σ_s |G_s|², G_s the image of sample s's own contribution. The samples are split into
//! classes whose images do not overlap: by the sample's column and row in its elemental image,
//! taken modulo `angular_x` and `angular_y` (one view's samples lie on a regular grid of
//! directions, so two of one class are that many sample angles apart whatever their depths;
//! classing by where the eye sees each sample's surface point instead put neighbouring samples
//! of one hogel into one cell wherever the eye sees them closer than one sample angle, and
//! their cross terms stayed in every partition), and by the hogel that carries it, modulo
//! `hogel` along each axis (in the paper's Algorithm 1 a sample reaches only its own hogel's
//! pixels, and two hogels `hogel` apart are farther apart than the pupil's footprint, so no
//! surface point sends light through both; hogels therefore add as intensities, as with the
//! paper's phases independent per light-field sample). Each angular class is one run of the
//! method's real kernel on the compared pixels (its rounding, window, visibility and encoding
//! are what is measured); the hologram is cut into its hogel classes, each part reconstructed,
//! and the intensities added. What is left of
//! the cross terms (the tails of spots a class keeps apart) is measured by a second partition
//! with twice the angular classes along x ([`Partition::doubled`]), through one pupil at one
//! wavelength ([`Look::wavelength`]): the PSNR between the two is reported as the subsets'
//! agreement.
//!
//! With one phase per surface cell ([`PhaseModel::Surface`]) the samples of one cell share
//! their phase whichever hogel carries them, so they add coherently: E[I] = Σ_c |G_c|², G_c
//! the image of cell c's samples. The classes are then sets of cells `angular_x` (`angular_y`)
//! cells apart along x/d (y/d), every sample of a cell in its class, and no split by hogel
//! ([`Split::Cells`]). A deterministic phase (zero, smooth) has one class: its image
//! ([`Split::Whole`]).
//!
//! The kernel's hologram is linear in the samples; an encoding is not (a class's sparse
//! hologram, phase-only encoded, would light every pixel), so the classes are computed with
//! the complex field and the validation measures the encoding's own error beside it.

use std::time::Instant;

use rayon::prelude::*;

use crate::cgh::method::Method;
use crate::cgh::{Hologram, PhaseModel, SlmGrid};
use crate::display::Design;
use crate::display::design::Grid;
use crate::lightfield::{HogelRect, LightField};
use crate::metrics::Image;
use crate::pipeline::{self, Rendered};
use crate::reconstruct::{Eye, PupilField, Setup};

use super::ValidateError;

/// What a partition's classes are made of: how the phases of two samples relate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Split {
    /// Independent phases per sample: classes by the sample's place in its elemental image.
    Angle,
    /// One phase per surface cell ([`PhaseModel::Surface`] of `cell_rad`): classes by the
    /// cell, `angular_x` and `angular_y` cells apart along x/d and y/d, every sample of a cell
    /// in its class (they add coherently, through whichever hogels carry them).
    Cells {
        /// The cell's angle, radians.
        cell_rad: f64,
    },
    /// A deterministic phase (zero, smooth): one class, the image itself.
    Whole,
}

/// How a light field's samples are split into classes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Partition {
    /// Angular classes along x (surface cells apart, with [`Split::Cells`]).
    pub angular_x: u32,
    /// Angular classes along y.
    pub angular_y: u32,
    /// Hogel classes along each axis (1: no split by hogel).
    pub hogel: u32,
    /// What the classes are made of.
    pub split: Split,
}

impl Partition {
    /// One class: every sample together.
    pub fn whole() -> Partition {
        Partition {
            angular_x: 1,
            angular_y: 1,
            hogel: 1,
            split: Split::Whole,
        }
    }

    /// The same partition with twice the angular classes along x (a deterministic phase has
    /// no cross terms to average: itself).
    pub fn doubled(self) -> Partition {
        if self.split == Split::Whole {
            return self;
        }
        Partition {
            angular_x: 2 * self.angular_x,
            ..self
        }
    }

    /// Angular classes in all.
    pub fn angular(&self) -> u32 {
        self.angular_x * self.angular_y
    }

    /// The class of sample `s` of `lf`.
    fn class_of(&self, lf: &LightField, s: usize) -> u32 {
        match self.split {
            Split::Angle => self.angular_class(s % lf.view_px(), lf.views.elemental_px.x as usize),
            Split::Cells { cell_rad } => {
                let [i, j, _] = PhaseModel::surface_cell(cell_rad, &lf.position[s]);
                let m = |v: i64, k: u32| v.rem_euclid(i64::from(k)) as u32;
                m(i, self.angular_x) + self.angular_x * m(j, self.angular_y)
            }
            Split::Whole => 0,
        }
    }

    /// Classes in all (angular × hogel).
    pub fn classes(&self) -> u32 {
        self.angular() * self.hogel * self.hogel
    }

    /// The angular class of pixel `k` of an elemental image `width` pixels wide: its column
    /// modulo `angular_x` and its row modulo `angular_y`. One view's pixels sample directions
    /// on a regular grid, so two samples of one class are at least `angular_x` (`angular_y`)
    /// sample angles apart whatever their depths.
    fn angular_class(&self, k: usize, width: usize) -> u32 {
        let (u, v) = ((k % width) as u32, (k / width) as u32);
        u % self.angular_x + self.angular_x * (v % self.angular_y)
    }
}

/// One reconstruction setting: the eye (its pupil in the crop's own frame) and the depths.
#[derive(Clone, Copy)]
pub struct Look<'a> {
    /// The crop as an SLM of its own, and the eye relief.
    pub setup: Setup,
    /// The pupils, in the crop's frame (all of them set the pupil plane's window, so that
    /// every look at one crop samples its images alike).
    pub eyes: &'a [Eye],
    /// How many of them (the first) are focused and returned.
    pub focused: usize,
    /// The pupil-plane window's least reach from the crop's centre (m), so that the image
    /// window holds all the light the crop sends toward the pupils.
    pub reach_m: f64,
    /// The focus depths.
    pub depths: &'a [f64],
    /// Only this wavelength (index into the design's), the others left empty; `None`: all.
    pub wavelength: Option<usize>,
}

/// What the classes of one candidate gave: per pupil, per wavelength, per depth, the summed
/// intensity; and the seconds spent.
pub struct Expected {
    /// `images[pupil][wavelength][depth]`.
    pub images: Vec<Vec<Vec<Image>>>,
    /// Seconds in the kernel and encoding, summed over the classes (several run at once).
    pub cgh_s: f64,
    /// Seconds of the whole expected intensity, wall clock: every class's kernel run and
    /// reconstruction.
    pub reconstruct_s: f64,
    /// Kernel pairs evaluated, all classes and wavelengths.
    pub pairs: u64,
}

/// `method`'s expected intensity through `look` on the pixels `crop`, from its rendered light
/// field, with the classes of `partition`.
pub fn expected(
    design: &Design,
    rendered: &Rendered,
    method: &Method,
    phases: PhaseModel,
    crop: HogelRect,
    partition: Partition,
    look: &Look,
) -> Result<Expected, ValidateError> {
    let lf = &rendered.light_field;
    let classes: Vec<u32> = (0..lf.len()).map(|s| partition.class_of(lf, s)).collect();
    let hogel_px = pipeline::hogel_px(design, method.kernel);
    let (mut cgh_s, mut pairs) = (0.0, 0u64);
    let wall = Instant::now();
    let mut sums: Option<Vec<Vec<Vec<Sum>>>> = None;
    // Classes are computed a few at a time, kernel and reconstruction together, so that both
    // cores stay busy when a class has few parts (no split by hogel: one per wavelength) or
    // its kernel is a small FFT; their images are added in class order, so the sums do not
    // depend on the chunking.
    let lit = look.wavelength.map_or(design.wavelengths_m.len(), |_| 1);
    let per_class = lit * (partition.hogel * partition.hogel) as usize;
    let chunk = (4 * rayon::current_num_threads()).div_ceil(per_class.max(1)) as u32;
    let classes_n = partition.angular();
    let pixels = method.kernel.tiles().then_some(crop);
    let class_views = |a: u32| -> Result<ClassViews, ValidateError> {
        let start = Instant::now();
        let subset = Rendered {
            light_field: only(lf, &classes, a),
            render_s: 0.0,
        };
        // Through one wavelength only (the residual's look): only its hologram.
        let (holograms, class_pairs) = match look.wavelength {
            Some(w) => (
                vec![(
                    w,
                    pipeline::compute_one(design, &subset, method, phases, pixels, w)?,
                )],
                pipeline::computed_pairs(&subset.light_field, method, pixels),
            ),
            None => {
                let computed = pipeline::compute(design, &subset, method, phases, pixels)?;
                let pairs = computed.pairs;
                (computed.holograms.into_iter().enumerate().collect(), pairs)
            }
        };
        let kernel_s = start.elapsed().as_secs_f64();
        let parts: Vec<(usize, Hologram)> = holograms
            .into_iter()
            .flat_map(|(l, h)| {
                let h = pipeline::crop(&h, crop);
                split(&h, hogel_px, partition.hogel)
                    .into_iter()
                    .map(move |p| (l, p))
            })
            .collect();
        let per_part = parts
            .par_iter()
            .map(|(l, h)| Ok((*l, views(h, look)?)))
            .collect::<Result<Vec<_>, ValidateError>>()?;
        Ok(ClassViews {
            kernel_s,
            pairs: class_pairs,
            parts: per_part,
        })
    };
    for first in (0..classes_n).step_by(chunk.max(1) as usize) {
        let done = (first..(first + chunk).min(classes_n))
            .into_par_iter()
            .map(class_views)
            .collect::<Result<Vec<_>, ValidateError>>()?;
        let acc = sums.get_or_insert_with(|| {
            (0..look.focused)
                .map(|_| {
                    design
                        .wavelengths_m
                        .iter()
                        .map(|_| Vec::new())
                        .collect::<Vec<_>>()
                })
                .collect()
        });
        for class in done {
            cgh_s += class.kernel_s;
            pairs += class.pairs;
            for (l, per_eye) in class.parts {
                for (e, stack) in per_eye.into_iter().enumerate() {
                    add(&mut acc[e][l], stack);
                }
            }
        }
    }
    let reconstruct_s = wall.elapsed().as_secs_f64();
    let sums = sums.expect("at least one class");
    let mut images = Vec::new();
    for (e, per_eye) in sums.into_iter().enumerate() {
        let mut per_l = Vec::new();
        for (l, stack) in per_eye.into_iter().enumerate() {
            per_l.push(if look.wavelength.is_some_and(|w| w != l) {
                Vec::new()
            } else if stack.is_empty() {
                // A wavelength no class lit: dark images of the right size.
                let blank = Hologram::over(
                    crop,
                    design.wavelengths_m[l],
                    vec![Default::default(); (crop.width * crop.height) as usize],
                );
                views(&blank, look)?.swap_remove(e)
            } else {
                stack
                    .into_iter()
                    .map(|(w, h, d)| Image::new(w, h, d))
                    .collect::<Result<Vec<_>, _>>()?
            });
        }
        images.push(per_l);
    }
    Ok(Expected {
        images,
        cgh_s,
        reconstruct_s,
        pairs,
    })
}

/// The images of one hologram (on the crop) through each of `look`'s eyes at its depths, as
/// power per image pixel (the focused irradiance times the pixel's area, in µm²). The image
/// pixels subtend one angle from the pupil at every depth (their pitch grows as the focus
/// distance), so power per pixel is what a radiance maps to, as in the ideal image; the
/// irradiance itself falls as the focus distance squared, and a uniform plane seen at three
/// focus depths differed from the ideal image by up to 3.6× between them.
pub fn views(h: &Hologram, look: &Look) -> Result<Vec<Vec<Image>>, ValidateError> {
    let local = local(h);
    PupilField::for_eyes_within(&local, &look.setup, look.eyes, look.reach_m)?
        .iter()
        .take(look.focused)
        .map(|field| {
            look.depths
                .iter()
                .map(|&d| {
                    let view = field.focus(d)?;
                    let area_um2 = (view.geometry.pitch_m * 1e6).powi(2);
                    Ok(view.image.scaled(area_um2)?)
                })
                .collect()
        })
        .collect()
}

/// The crop's hologram placed as an SLM of its own (the crop's frame).
pub fn local(h: &Hologram) -> Hologram {
    Hologram {
        x0: 0,
        y0: 0,
        ..h.clone()
    }
}

/// The crop's own SLM: `grid` cut to `crop`'s size.
pub fn crop_grid(grid: &SlmGrid, crop: HogelRect) -> SlmGrid {
    SlmGrid {
        pixels: Grid {
            x: crop.width,
            y: crop.height,
        },
        ..*grid
    }
}

/// One class's images: its kernel's seconds, its pairs, and per part (wavelength index, the
/// images through each eye at each depth).
struct ClassViews {
    kernel_s: f64,
    pairs: u64,
    parts: Vec<(usize, Vec<Vec<Image>>)>,
}

/// A running sum of images: width, height, data.
type Sum = (usize, usize, Vec<f64>);

/// Add a stack's images into running sums (one per depth, with the images' sizes).
fn add(acc: &mut Vec<Sum>, stack: Vec<Image>) {
    if acc.is_empty() {
        *acc = stack
            .into_iter()
            .map(|i| (i.width(), i.height(), i.into_data()))
            .collect();
        return;
    }
    for (a, b) in acc.iter_mut().zip(stack) {
        a.2.iter_mut().zip(b.data()).for_each(|(x, y)| *x += y);
    }
}

/// `lf` with only the samples of class `a` (the others emptied).
fn only(lf: &LightField, classes: &[u32], a: u32) -> LightField {
    let mut out = lf.clone();
    for (s, &c) in classes.iter().enumerate() {
        if c != a {
            out.depth[s] = f64::INFINITY;
            out.colour[s] = [0.0; 3];
        }
    }
    out
}

/// `h` cut into its hogel classes: pixels of hogels (i, j) with the same (i mod m, j mod m)
/// together; classes with no light are dropped.
fn split(h: &Hologram, hogel_px: Grid, m: u32) -> Vec<Hologram> {
    if m <= 1 {
        return vec![h.clone()];
    }
    let mut parts: Vec<Option<Hologram>> = vec![None; (m * m) as usize];
    for j in 0..h.height {
        for i in 0..h.width {
            let v = h.field[(j * h.width + i) as usize];
            if v.norm_sqr() == 0.0 {
                continue;
            }
            let (hx, hy) = ((h.x0 + i) / hogel_px.x, (h.y0 + j) / hogel_px.y);
            let c = ((hx % m) + m * (hy % m)) as usize;
            let part = parts[c].get_or_insert_with(|| Hologram {
                field: vec![Default::default(); h.field.len()],
                ..h.clone()
            });
            part.field[(j * h.width + i) as usize] = v;
        }
    }
    parts.into_iter().flatten().collect()
}
