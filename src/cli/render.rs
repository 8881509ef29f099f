//! `holodesign render`: render a scene's holographic light field for a design and write it as
//! colour and depth mosaics of the elemental images (PNG, like the paper's Fig. 4).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Args;
use holodesign::display::Design;
use holodesign::lightfield::{self, CameraLayout, HogelRect, mosaic};
use holodesign::scene::Scene;

use super::Outcome;
use super::design_args::DesignArgs;
use super::output::write_png;

/// Arguments of `render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    #[command(flatten)]
    design: DesignArgs,
    #[command(flatten)]
    scene: SceneArgs,
    /// Camera layout: offset (the paper's), center-camera (Zhang et al. 2015), single-hogel
    /// (Maimone et al. 2017), pixel-hogels (one per SLM pixel, for the reference kernel),
    /// stereogram (at the hogel centres, each frustum the hogel's band about its chief ray).
    #[arg(long, default_value = "offset", value_name = "LAYOUT")]
    cameras: String,
    /// Render only this rectangle of hogels: first column, first row, columns, rows.
    #[arg(long, value_name = "X0,Y0,W,H", value_delimiter = ',')]
    tile: Option<Vec<u32>>,
    /// Output folder for colour.png and depth.png.
    #[arg(short, long, default_value = "render", value_name = "DIR")]
    output: PathBuf,
}

/// `--scene` and `--fit`: the scene to use.
#[derive(Debug, Clone, Args)]
pub struct SceneArgs {
    /// A built-in scene (points, plane, spring, occluders, bunny) or an OBJ file.
    #[arg(
        long = "scene",
        id = "scene",
        default_value = "bunny",
        value_name = "NAME|FILE"
    )]
    pub name: String,
    /// Scale and place the scene to fill the design's viewing volume.
    #[arg(long)]
    pub fit: bool,
}

impl SceneArgs {
    /// The scene, for a design.
    pub fn load(&self, design: &Design) -> anyhow::Result<Scene> {
        load_scene(&self.name, self.fit, design)
    }
}

/// The scene a `--scene` value names, for a design.
pub fn load_scene(name: &str, fit: bool, design: &Design) -> anyhow::Result<Scene> {
    Ok(holodesign::inputs::scene(name, fit, design)?)
}

/// The `--tile X0,Y0,W,H` rectangle of hogels.
pub fn parse_tile(values: Option<&[u32]>) -> anyhow::Result<Option<HogelRect>> {
    match values {
        None => Ok(None),
        Some(&[x0, y0, width, height]) => Ok(Some(HogelRect {
            x0,
            y0,
            width,
            height,
        })),
        Some(v) => bail!("tile: needs four values X0,Y0,W,H, got {}", v.len()),
    }
}

pub fn run(args: RenderArgs) -> anyhow::Result<Outcome> {
    let design = args.design.design()?;
    let layout = CameraLayout::from_name(&args.cameras).with_context(|| {
        format!(
            "cameras: '{}' is not one of {}",
            args.cameras,
            CameraLayout::NAMES.join(", ")
        )
    })?;
    let rect = parse_tile(args.tile.as_deref())?;
    let scene = args.scene.load(&design)?;
    let triangles = scene.triangles();
    // Say so when the depth range cuts the scene: the near and far planes clip it.
    let (near, far) = (design.depth_near_m, design.depth_far_m);
    let depths: Vec<f64> = triangles
        .iter()
        .flat_map(|t| t.positions.iter().map(|p| -p.z))
        .collect();
    let (lo, hi) = depths
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &d| {
            (a.min(d), b.max(d))
        });
    if !depths.is_empty() && (lo < near || hi > far) {
        eprintln!(
            "warning: the scene spans {:.1}-{:.1} mm from the SLM but the depth range is {:.1}-{:.1} mm: \
             the near and far planes cut it (widen --depth-range-mm, or --fit)",
            lo * 1e3,
            hi * 1e3,
            near * 1e3,
            far * 1e3
        );
    }
    let views = lightfield::views(&design, layout, rect)?;
    let start = Instant::now();
    let lf = lightfield::render_triangles(&triangles, views);
    let seconds = start.elapsed().as_secs_f64();
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    let colour = args.output.join("colour.png");
    let depth = args.output.join("depth.png");
    write_png(&colour, mosaic::colour(&lf))?;
    write_png(&depth, mosaic::depth(&lf, near, far))?;
    let v = &lf.views;
    let hit = lf.depth.iter().filter(|d| d.is_finite()).count();
    println!(
        "holodesign render: scene '{}' ({} triangles), {} cameras, {} views of {}x{} px ({} hogels of {}x{} SLM px), \
         d_cz {:.3} mm, laid out at {:.0} nm",
        scene.name,
        triangles.len(),
        args.cameras,
        v.views.len(),
        v.elemental_px.x,
        v.elemental_px.y,
        v.grid.x as u64 * v.grid.y as u64,
        v.hogel_px.x,
        v.hogel_px.y,
        v.camera_distance_m * 1e3,
        v.wavelength_m * 1e9
    );
    println!(
        "  {} light-field px ({:.1} % see a surface) in {:.3} s ({:.3e} px/s); wrote {} and {}",
        lf.len(),
        100.0 * hit as f64 / lf.len().max(1) as f64,
        seconds,
        lf.len() as f64 / seconds,
        colour.display(),
        depth.display()
    );
    Ok(Outcome::Success)
}
