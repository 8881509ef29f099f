//! Charts through the public API: every panel kind renders at its size, bad data is named
//! before anything is drawn, and the contact sheet places its images. `write_samples` (run
//! with `--ignored`) writes each sample chart to the temporary folder for looking at.

use holodesign::plot::{
    Curve, Figure, Heatmap, Lines, Marker, Panel, PanelAxes, PlotError, Scatter, Series,
    contact_sheet, render_png,
};

/// Eq. of the paper's Fig. 16 setting: the SLM at the distance where a hologram of pitch `p`
/// diffracts 532 nm over a 10 mm eye box, and the field of view a width `w` subtends there.
fn fov_deg(pitch_um: f64, width_mm: f64) -> Option<f64> {
    let sin = 0.532 / (2.0 * pitch_um);
    (sin < 1.0).then(|| {
        let d_mm = 10.0 / (2.0 * sin.asin().tan());
        (2.0 * (width_mm / (2.0 * d_mm)).atan()).to_degrees()
    })
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| lo + (hi - lo) * k as f64 / (n - 1) as f64)
        .collect()
}

fn logspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    linspace(lo, hi, n)
        .into_iter()
        .map(|t| 10f64.powf(t))
        .collect()
}

/// Fig. 16: field of view over pitch and SLM width, with a dashed divider and products.
fn fig16(n: usize, log_x: bool, lo_pitch: f64) -> Heatmap {
    let x = if log_x {
        logspace(lo_pitch.log10(), 1.0, n)
    } else {
        linspace(1.0, 10.0, n)
    };
    let y = linspace(5.0, 100.0, n);
    let z = y
        .iter()
        .map(|&w| x.iter().map(|&p| fov_deg(p, w)).collect())
        .collect();
    let divider = linspace(1.0, 10.0, 60)
        .into_iter()
        .map(|p: f64| (p, 10.0 / (2.0 * (0.532 / (2.0 * p)).asin().tan())))
        .collect();
    Heatmap {
        axes: PanelAxes::new(
            "Field of view of an SLM at its eye-box distance",
            "pixel pitch (um)",
            "SLM width (mm)",
        )
        .log_x(log_x),
        z_label: "field of view (deg)".into(),
        x,
        y,
        z,
        contours: (1..=14).map(|k| 10.0 * f64::from(k)).collect(),
        curves: vec![Curve::new("SLM width = distance", divider).dashed(true)],
        markers: vec![
            Marker::new("PLUTO 8 um", 8.0, 15.36),
            Marker::new("GAEA 3.74 um", 3.74, 15.36),
            Marker::new("LETO 6.4 um", 6.4, 12.29),
            Marker::new("Meadowlark 9.2 um", 9.2, 17.6),
            Marker::new("4K LCoS 3.74 um", 3.74, 14.3),
        ],
        ..Heatmap::default()
    }
}

/// Six power laws on log-log axes, one with a gap, one dashed, two reference lines.
fn loglog() -> Lines {
    let depths = logspace(-1.0, 1.3, 80);
    let curves = [1.0, 2.0, 3.74, 4.5, 6.4, 8.0]
        .iter()
        .enumerate()
        .map(|(k, &pitch)| {
            let points = depths.iter().map(|&d| {
                // A gap in one curve: points with a non-finite value break it.
                let gap = k == 2 && (1.0..1.6).contains(&d);
                let y = pitch * 0.02 * d.powf(1.0 + 0.1 * k as f64) + 1e-3 * pitch;
                (d, if gap { f64::NAN } else { y })
            });
            Curve::new(format!("pitch {pitch} um"), points.collect()).dashed(k == 5)
        });
    Lines {
        axes: PanelAxes::new(
            "Spot size against focus depth",
            "focus depth (m)",
            "spot size (mm)",
        )
        .log_x(true)
        .log_y(true),
        curves: curves.collect(),
        vlines: vec![
            Marker::new("depth of field", 0.5, 0.0),
            Marker::new("hyperfocal", 6.0, 0.0),
        ],
        markers: vec![Marker::new("design point", 2.0, 0.2)],
    }
}

/// Four series of points on a log x axis, a dashed front, a labelled and a ringed point.
fn scatter() -> Scatter {
    let series = (0..4).map(|k| {
        let points = (0..12).map(|i| {
            let t = 10f64.powf(f64::from(i) / 4.0 + f64::from(k) * 0.3);
            (t, 15.0 + 4.0 * t.ln() - 2.0 * f64::from(k))
        });
        Series::new(format!("method {k}"), points.collect())
    });
    let front = (0..8)
        .map(|i| (10f64.powf(f64::from(i) / 2.5), 15.0 + 3.0 * f64::from(i)))
        .collect();
    Scatter {
        axes: PanelAxes::new("Error against time", "time (s)", "PSNR (dB)").log_x(true),
        series: series.collect(),
        curves: vec![Curve::new("Pareto front", front).dashed(true)],
        markers: vec![Marker::new(
            "method 1, point 3",
            10f64.powf(0.75 + 0.3),
            15.0 + 4.0 * 10f64.powf(1.05).ln() - 2.0,
        )],
        highlights: vec![Marker::new("paper point", 10.0, 24.2)],
    }
}

fn figure(panels: Vec<Panel>) -> Figure {
    Figure::new("", panels, (800, 600))
}

/// The decoded PNG's size and number of distinct colours.
fn decode(png: &[u8]) -> (u32, u32, usize) {
    let img = image::load_from_memory_with_format(png, image::ImageFormat::Png)
        .expect("render_png returns a valid PNG")
        .to_rgb8();
    let colours: std::collections::HashSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    (img.width(), img.height(), colours.len())
}

#[test]
fn every_panel_kind_renders_at_its_size() {
    for (panel, least) in [
        (Panel::Heatmap(fig16(40, false, 1.0)), 200),
        (Panel::Lines(loglog()), 50),
        (Panel::Scatter(scatter()), 50),
    ] {
        let (w, h, colours) = decode(&render_png(&figure(vec![panel])).unwrap());
        assert_eq!((w, h), (800, 600));
        assert!(
            colours > least,
            "only {colours} colours: the chart looks blank"
        );
    }
    let mut two = figure(vec![
        Panel::Heatmap(fig16(20, true, 1.0)),
        Panel::Lines(loglog()),
    ]);
    two.title = "Two panels".into();
    (two.panel_width, two.height) = (500, 400);
    let (w, h, _) = decode(&render_png(&two).unwrap());
    assert_eq!((w, h), (1000, 400));
}

fn data_error(fig: &Figure) -> String {
    match render_png(fig) {
        Err(PlotError::Data { reason, .. }) => reason,
        other => panic!("expected a data error, got {other:?}"),
    }
}

#[test]
fn bad_data_is_a_data_error_not_a_panic() {
    assert!(data_error(&figure(vec![])).contains("no panels"));
    let heatmap = |change: &dyn Fn(&mut Heatmap)| {
        let mut h = fig16(10, false, 1.0);
        change(&mut h);
        data_error(&figure(vec![Panel::Heatmap(h)]))
    };
    assert!(
        heatmap(&|h| {
            h.z.pop();
        })
        .contains("rows")
    );
    assert!(
        heatmap(&|h| {
            h.z[3].pop();
        })
        .contains("z row 3")
    );
    assert!(heatmap(&|h| h.x.clear()).contains("x is empty"));
    assert!(heatmap(&|h| h.z = vec![vec![None; 10]; 10]).contains("no finite value"));
    assert!(heatmap(&|h| (h.axes.log_y, h.y[0]) = (true, 0.0)).contains("logarithmic"));
    let lines = |change: &dyn Fn(&mut Lines)| {
        let mut l = loglog();
        change(&mut l);
        data_error(&figure(vec![Panel::Lines(l)]))
    };
    let reason = lines(&|l| l.curves[1].points[4].1 = -2.0);
    assert!(
        reason.contains("pitch 2 um") && reason.contains("logarithmic"),
        "{reason}"
    );
    assert!(lines(&|l| l.vlines[0].x = 0.0).contains("vertical line"));
    assert!(lines(&|l| l.curves.clear()).contains("no curves"));
    let nothing = lines(&|l| {
        l.curves
            .iter_mut()
            .for_each(|c| c.points = vec![(f64::NAN, 1.0)])
    });
    assert!(nothing.contains("nothing to draw"));
    assert!(lines(&|l| l.markers[0].x = 1e200).contains("too large"));
    let mut s = scatter();
    s.series[2].points[0].0 = -1.0;
    assert!(data_error(&figure(vec![Panel::Scatter(s)])).contains("series 'method 2'"));

    let mut h = fig16(10, false, 1.0);
    h.axes.title.clear();
    h.x.reverse();
    match render_png(&figure(vec![Panel::Lines(loglog()), Panel::Heatmap(h)])) {
        Err(PlotError::Data { chart, reason }) => {
            assert_eq!(chart, "panel 2");
            assert!(reason.contains("x must increase"), "{reason}");
        }
        other => panic!("expected a data error, got {other:?}"),
    }
    let mut fig = figure(vec![Panel::Lines(loglog())]);
    fig.panel_width = 10;
    assert!(data_error(&fig).contains("too small"));
}

#[test]
fn degenerate_but_valid_data_renders() {
    // One cell, a constant field, one point per curve.
    let h = Heatmap {
        axes: PanelAxes::new("", "x", "y").log_x(true),
        z_label: "z".into(),
        x: vec![1.0],
        y: vec![2.0],
        z: vec![vec![Some(3.0)]],
        contours: vec![3.0],
        ..Heatmap::default()
    };
    let l = Lines {
        axes: PanelAxes::new("flat", "x", "y"),
        curves: vec![Curve::new("one point", vec![(1.0, 1.0)])],
        ..Lines::default()
    };
    let fig = Figure::new("", vec![Panel::Heatmap(h), Panel::Lines(l)], (300, 200));
    let (w, h, _) = decode(&render_png(&fig).unwrap());
    assert_eq!((w, h), (600, 200));
}

#[test]
fn a_sheet_places_each_image_in_its_cell_and_refuses_ragged_rows() {
    let red = image::RgbImage::from_pixel(4, 4, image::Rgb([255, 0, 0]));
    let captions = ["a".to_string(), "b".to_string()];
    let png = contact_sheet("t", &captions, &[("row".into(), vec![Some(red), None])]).unwrap();
    let sheet = image::load_from_memory(&png).unwrap().to_rgb8();
    // The sheet's layout: a 110 px label column, 200 px tiles 8 px apart, under a title
    // strip of 16 px · 1.8 and two caption lines of 13 px · 1.3, then a gap.
    let top = (16.0f64 * 1.8).ceil() as u32 + 2 * (13.0f64 * 1.3).ceil() as u32 + 8;
    let y = top + 100;
    assert_eq!(sheet.get_pixel(110 + 100, y).0, [255, 0, 0]);
    assert_eq!(sheet.get_pixel(110 + 208 + 100, y).0, [255, 255, 255]);
    let ragged = contact_sheet("t", &captions[..1], &[("row".into(), vec![None, None])]);
    assert!(matches!(ragged, Err(PlotError::Data { .. })));
}

/// The sample charts: each panel kind, missing values, a large log-log heatmap, a
/// two-panel figure.
pub fn samples() -> Vec<(&'static str, Figure)> {
    let mut large = fig16(120, true, 1.0);
    large.axes.log_y = true;
    let mut missing = fig16(90, true, 0.16);
    missing.axes.title = "Field of view, pitch below λ/2 has none".into();
    missing.markers = vec![Marker::new("edge marker 9.9 um", 9.9, 60.0)];
    let samples = [
        (
            "fig16",
            figure(vec![Panel::Heatmap(fig16(200, false, 1.0))]),
        ),
        ("loglog", figure(vec![Panel::Lines(loglog())])),
        ("scatter", figure(vec![Panel::Scatter(scatter())])),
        ("missing", figure(vec![Panel::Heatmap(missing)])),
        (
            "large_logy",
            Figure::new("", vec![Panel::Heatmap(large)], (1600, 1200)),
        ),
        (
            "two_panels",
            Figure::new(
                "Design space at 532 nm",
                vec![
                    Panel::Heatmap(fig16(80, false, 1.0)),
                    Panel::Lines(loglog()),
                ],
                (640, 480),
            ),
        ),
    ];
    samples.into()
}

/// Writes the sample charts to the temporary folder for looking at:
/// `cargo test --test it plot::write_samples -- --ignored`.
#[test]
#[ignore = "writes PNGs for inspection"]
fn write_samples() {
    for (name, fig) in samples() {
        let path = std::env::temp_dir().join(format!("holodesign_{name}.png"));
        std::fs::write(&path, render_png(&fig).unwrap()).unwrap();
        println!("{}", path.display());
    }
}
