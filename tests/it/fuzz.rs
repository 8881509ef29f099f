//! Fuzzed parsers (issue 15): property-based fuzz targets, on stable Rust, for every parser of
//! user input: the design TOML and its grids, sweep specs, OBJ meshes, `.npy` headers, the
//! renderer configuration, and the design flags of the command line (in process, through the
//! binary's own clap struct, and a few cases through the built binary). Each target feeds
//! hostile input (seeds from the repository mutated: numbers replaced by extremes, keys dropped,
//! duplicated or moved, text truncated, bytes inserted; and wholly random text and bytes) and
//! asserts that the parser returns a value or a clean error naming its field: no panic, no
//! hang, no allocation sized by a count nobody checked, and no NaN or infinity where the tool
//! promises finite numbers.
//!
//! `cargo test --test it fuzz::` runs `HOLODESIGN_FUZZ_CASES` cases per target (default 1000);
//! `cargo test --release --test it fuzz:: -- --ignored --nocapture` runs [`LONG_CASES`] per target
//! ([`LONG_BINARY_CASES`] through the binary) and prints cases, panics and seconds for each.
//! Failures are not persisted (a CI run must not write into the source tree): the failing input
//! is in the message, and an input that once failed is kept below as a named regression test.

use std::alloc::{GlobalAlloc, Layout, System};
use std::borrow::Borrow;
use std::cell::{Cell, RefCell};
use std::collections::BTreeMap;
use std::fmt::Debug;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, LazyLock, Mutex};
use std::time::{Duration, Instant};

use clap::Parser;
use holodesign::catalogue::{self, Slm};
use holodesign::cgh::npy::{self, NpyType};
use holodesign::display::design::parse_grid;
use holodesign::display::metrics::layout_report;
use holodesign::display::{Design, DesignSpec, Illumination, evaluate};
use holodesign::export::RendererConfig;
use holodesign::scene::parse_obj;
use holodesign::sweep::{Plan, SweepSpec, run};
use num_complex::Complex64;
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use serde_json::{Value, json};

/// The design flags of the binary, compiled into this test so that clap parses them in process
/// exactly as `holodesign model` does (the binary's modules are not part of the library).
#[path = "../../src/cli/design_args.rs"]
mod design_args;

/// Cases per target in the long run.
const LONG_CASES: u32 = 100_000;
/// Cases of the long run that go through the built binary (a process each).
const LONG_BINARY_CASES: u32 = 10_000;
/// Cases per target in the short run when `HOLODESIGN_FUZZ_CASES` is not set.
const SHORT_CASES: u32 = 1000;
/// Cases through the binary in the short run.
const SHORT_BINARY_CASES: u32 = 50;

/// Longest one case may run before it counts as a hang. Every case takes milliseconds; the
/// guard only turns a hang into a failure that names its input instead of a stuck test run.
const HANG: Duration = Duration::from_secs(60);

// ---------------------------------------------------------------------------------------------
// The runner: cases, the largest allocation of a case, the hang guard.

/// Each allocation's size is noted per thread, so that a case can assert that nothing it did
/// allocated more than its input justifies.
struct Tracking;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

fn note(size: usize) {
    let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
}

// SAFETY: every call is passed on to `System` unchanged; noting a size does not allocate.
unsafe impl GlobalAlloc for Tracking {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Tracking = Tracking;

/// `f`'s result and the largest single allocation it made, bytes.
fn largest_allocation<T>(f: impl FnOnce() -> T) -> (T, usize) {
    LARGEST.with(|l| l.set(0));
    let out = f();
    (out, LARGEST.with(Cell::get))
}

/// The most one case of a text target may allocate at once: a sweep axis holds at most a
/// million values of 32 bytes; nothing else comes near.
const MAX_CASE_ALLOCATION: usize = 64 << 20;

/// Aborts the run when one case outlives [`HANG`], printing the input.
struct Watchdog {
    current: Arc<Mutex<Option<(Instant, String)>>>,
    done: Arc<AtomicBool>,
}

impl Watchdog {
    fn start(target: &'static str) -> Watchdog {
        let current = Arc::new(Mutex::new(None::<(Instant, String)>));
        let done = Arc::new(AtomicBool::new(false));
        let (c, d) = (current.clone(), done.clone());
        std::thread::spawn(move || {
            while !d.load(Ordering::Relaxed) {
                std::thread::sleep(Duration::from_millis(200));
                let guard = c.lock().unwrap_or_else(|e| e.into_inner());
                if let Some((start, input)) = &*guard
                    && start.elapsed() > HANG
                {
                    eprintln!(
                        "fuzz {target}: one case has run for {HANG:?}, a hang; input:\n{input}"
                    );
                    std::process::exit(101);
                }
            }
        });
        Watchdog { current, done }
    }

    fn begin(&self, input: &dyn Debug) {
        *self.current.lock().unwrap_or_else(|e| e.into_inner()) =
            Some((Instant::now(), format!("{input:?}")));
    }

    fn end(&self) {
        *self.current.lock().unwrap_or_else(|e| e.into_inner()) = None;
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.done.store(true, Ordering::Relaxed);
    }
}

/// Cases per target of the short run.
fn short() -> u32 {
    short_cases(SHORT_CASES, 1)
}

/// Cases of the short run: `HOLODESIGN_FUZZ_CASES` divided by `per` (at least one), or
/// `default`.
fn short_cases(default: u32, per: u32) -> u32 {
    std::env::var("HOLODESIGN_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse::<u32>().ok())
        .map_or(default, |n| (n / per).max(1))
}

/// How far a case got (`refused`, `valid design`, ...): the runner prints the share of each,
/// which shows whether the generated inputs reach past the parser.
type Stage = &'static str;

/// What a property returns: the stage its input reached, or the failure.
type Outcome = Result<Stage, TestCaseError>;

/// Run `property` on `cases` inputs from `strategy` and print the target's line. A panic in the
/// property (or in the parser it calls) fails the case; proptest shrinks it and the test fails
/// with the smallest input found.
fn fuzz<S, V>(target: &'static str, cases: u32, strategy: S, property: impl Fn(&V) -> Outcome)
where
    S: Strategy,
    S::Value: Debug + Borrow<V>,
    V: ?Sized,
{
    let mut runner = TestRunner::new(Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 4096,
        ..Config::default()
    });
    let watchdog = Watchdog::start(target);
    let start = Instant::now();
    let slowest = Cell::new(Duration::ZERO);
    let stages = RefCell::new(BTreeMap::<Stage, u32>::new());
    let result = runner.run(&strategy, |input| {
        watchdog.begin(&input);
        let case = Instant::now();
        let outcome = property(input.borrow());
        slowest.set(slowest.get().max(case.elapsed()));
        watchdog.end();
        let stage = outcome?;
        *stages.borrow_mut().entry(stage).or_default() += 1;
        Ok(())
    });
    let seconds = start.elapsed().as_secs_f64();
    if let Err(e) = result {
        panic!("fuzz {target}: a failing case after {seconds:.1} s: {e}");
    }
    let shares: Vec<String> = stages
        .borrow()
        .iter()
        .map(|(stage, n)| format!("{stage} {:.0}%", 100.0 * *n as f64 / cases as f64))
        .collect();
    println!(
        "fuzz {target}: {cases} cases, 0 panics, {seconds:.1} s (slowest case {:.1} ms); {}",
        slowest.get().as_secs_f64() * 1e3,
        shares.join(", ")
    );
}

// ---------------------------------------------------------------------------------------------
// Hostile pieces: numbers, strings, edits of a seed text.

/// Numbers as text: zeros, extremes, overflowing integers, the spellings of NaN and infinity in
/// TOML, JSON-adjacent and Rust syntax, and values near the model's limits.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "0.0",
    "-0.0",
    "1",
    "-1",
    "2",
    "3",
    "7",
    "0.5",
    "3.74",
    "442",
    "532.5",
    "532.4999",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "-1e309",
    "5e-324",
    "1e-320",
    "1e-300",
    "1e-12",
    "1e-9",
    "1e9",
    "1000000000.5",
    "1e12",
    "1024",
    "1025",
    "4097",
    "65536",
    "100000",
    "100001",
    "1000000",
    "1000001",
    "2147483647",
    "-2147483648",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "9223372036854775808",
    "-9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
    "340282366920938463463374607431768211456",
    "nan",
    "+nan",
    "-nan",
    "NaN",
    "inf",
    "+inf",
    "-inf",
    "infinity",
    "-Infinity",
    "0x7fffffff",
    "0o17",
    "0b101",
    "1_000",
    "1e",
    ".5",
    "5.",
    "+5",
    "",
];

/// A number as text: mostly [`NUMBERS`], also any f64 or integer, and ordinary magnitudes.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => select(NUMBERS).prop_map(String::from),
        2 => (0.0f64..2000.0).prop_map(|v| format!("{v}")),
        1 => (0u32..100).prop_map(|v| v.to_string()),
        1 => any::<f64>().prop_map(|v| format!("{v:?}")),
        1 => any::<i64>().prop_map(|v| v.to_string()),
        1 => any::<u64>().prop_map(|v| v.to_string()),
    ]
}

/// Strings a field may hold: grids and near-grids, names, method labels, sites, and junk.
const STRINGS: &[&str] = &[
    "",
    "1x1",
    "16x9",
    "64x36",
    "3840x2160",
    "1920x1080",
    "4094x2464",
    "3x1",
    "2x2",
    "0x0",
    "1x0",
    "4294967295x4294967295",
    "4294967296x1",
    "1000000x1000000",
    "1000001x1",
    "500000x2",
    "2x2x2",
    "x",
    "-1x5",
    "1.5x2",
    " 7 × 9 ",
    "1e3x1",
    "NaN",
    "inf",
    "plane",
    "spherical",
    "Spherical",
    "prototype",
    "all",
    "divisors",
    "linear",
    "log",
    "lines",
    "heatmap",
    "scatter",
    "bunny",
    "occluders",
    "light-field/f32",
    "center-camera/f64",
    "single-hogel",
    "layer/16",
    "layer/0",
    "layer/1025",
    "layer/99999999999999999999999999999999999999999",
    "light-field/quantized:0",
    "light-field/amplitude:none",
    "stereogram",
    "stereogram/compensated",
    "stereogram/f32",
    "olas",
    "olas/hop:8",
    "olas/hop:0",
    "olas/hop:7",
    "olas/hop:4294967296",
    "olas/compensated",
    "centre",
    "corner",
    "discontinuity",
    "random",
    "smooth",
    "zero",
    "GAEA",
    "PLUTO",
    "\u{0}",
    "é",
    "99999999999999999999999999",
];

/// A string field's hostile value.
fn string() -> impl Strategy<Value = String> {
    prop_oneof![
        6 => select(STRINGS).prop_map(String::from),
        2 => (number(), number()).prop_map(|(a, b)| format!("{a}x{b}")),
        1 => "[ -~]{0,12}",
        1 => ".{0,6}",
    ]
}

/// `s` as the body of a TOML or JSON basic string.
fn escape(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => {
                out.push_str(&format!("\\u{:04x}", c as u32))
            }
            c => out.push(c),
        }
    }
    out
}

/// One edit of a seed text. Indices wrap around the count of what they pick.
#[derive(Debug, Clone)]
enum Edit {
    /// Replace the nth number.
    Number(usize, String),
    /// Replace the body of the nth quoted string.
    Quoted(usize, String),
    /// Rename the key of the nth `key = value` line.
    Key(usize, &'static str),
    DropLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    InsertLine(usize, String),
    Truncate(usize),
    Insert(usize, String),
    Delete(usize, usize),
}

/// Edits for a text whose keys are `keys` and whose inserted lines come from `line`.
fn edit(
    keys: &'static [&'static str],
    line: impl Strategy<Value = String> + Clone + 'static,
) -> impl Strategy<Value = Edit> {
    let junk = prop_oneof![
        3 => "[\\[\\]{}=,:\"'#. \n0-9a-z\\\\]{1,6}",
        1 => ".{1,6}",
    ];
    prop_oneof![
        6 => (any::<usize>(), number()).prop_map(|(n, s)| Edit::Number(n, s)),
        4 => (any::<usize>(), string()).prop_map(|(n, s)| Edit::Quoted(n, escape(&s))),
        2 => (any::<usize>(), select(keys)).prop_map(|(n, k)| Edit::Key(n, k)),
        2 => any::<usize>().prop_map(Edit::DropLine),
        1 => any::<usize>().prop_map(Edit::DuplicateLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        4 => (any::<usize>(), line).prop_map(|(n, l)| Edit::InsertLine(n, l)),
        1 => any::<usize>().prop_map(Edit::Truncate),
        1 => (any::<usize>(), junk).prop_map(|(n, s)| Edit::Insert(n, s)),
        1 => (any::<usize>(), 1usize..40).prop_map(|(n, k)| Edit::Delete(n, k)),
    ]
}

/// Byte ranges of the numbers in `text` (a run of digits, signs, points, exponents and
/// underscores that starts with a digit, or a sign or point before one, after a non-word
/// character).
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let body = |c: u8| c.is_ascii_digit() || b"+-._eE".contains(&c);
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        let starts = b[i].is_ascii_digit()
            || (b"+-.".contains(&b[i]) && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && !after_word {
            let mut j = i + 1;
            while j < b.len() && body(b[j]) {
                j += 1;
            }
            spans.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    spans
}

/// Byte ranges of the bodies of the double-quoted strings in `text`.
fn quoted_spans(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' && b[j] != b'\n' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            if j < b.len() && b[j] == b'"' {
                spans.push((i + 1, j));
            }
            i = j + 1;
        } else {
            i += 1;
        }
    }
    spans
}

/// The largest char boundary of `text` at most `at`.
fn boundary(text: &str, at: usize) -> usize {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn replace_span(text: &mut String, spans: &[(usize, usize)], n: usize, with: &str) {
    if !spans.is_empty() {
        let (a, b) = spans[n % spans.len()];
        text.replace_range(a..b, with);
    }
}

/// `seed` with `edits` applied in order.
fn apply(seed: &str, edits: &[Edit]) -> String {
    let mut text = seed.to_string();
    for e in edits {
        let mut lines: Vec<String> = text.split_inclusive('\n').map(String::from).collect();
        match e {
            Edit::Number(n, with) => {
                let spans = number_spans(&text);
                replace_span(&mut text, &spans, *n, with);
            }
            Edit::Quoted(n, with) => {
                let spans = quoted_spans(&text);
                replace_span(&mut text, &spans, *n, with);
            }
            Edit::Key(n, key) => {
                let keyed: Vec<usize> = (0..lines.len())
                    .filter(|&i| {
                        let l = lines[i].trim_start();
                        l.contains('=') && l.starts_with(|c: char| c.is_ascii_alphabetic())
                    })
                    .collect();
                if !keyed.is_empty() {
                    let i = keyed[n % keyed.len()];
                    let value = lines[i].split_once('=').map(|(_, v)| v.to_string());
                    lines[i] = format!("{key} ={}", value.unwrap_or_default());
                    text = lines.concat();
                }
            }
            Edit::DropLine(n) if !lines.is_empty() => {
                lines.remove(n % lines.len());
                text = lines.concat();
            }
            Edit::DuplicateLine(n) if !lines.is_empty() => {
                let line = lines[n % lines.len()].clone();
                lines.insert(n % lines.len(), line);
                text = lines.concat();
            }
            Edit::SwapLines(a, b) if !lines.is_empty() => {
                let n = lines.len();
                lines.swap(a % n, b % n);
                text = lines.concat();
            }
            Edit::InsertLine(n, line) => {
                lines.insert(n % (lines.len() + 1), format!("{line}\n"));
                text = lines.concat();
            }
            Edit::Truncate(n) => text.truncate(boundary(&text, n % (text.len() + 1))),
            Edit::Insert(n, s) => text.insert_str(boundary(&text, n % (text.len() + 1)), s),
            Edit::Delete(n, k) => {
                let a = boundary(&text, n % (text.len() + 1));
                let b = boundary(&text, a + k);
                text.replace_range(a..b, "");
            }
            _ => {}
        }
    }
    text
}

/// Text from one of `seeds` with up to `most` edits; now and then wholly random text instead.
fn mutated(
    seeds: &'static [&'static str],
    edit: impl Strategy<Value = Edit> + 'static,
    most: usize,
) -> impl Strategy<Value = String> {
    prop_oneof![
        12 => (select(seeds), prop::collection::vec(edit, 0..most))
            .prop_map(|(seed, edits)| apply(seed, &edits)),
        1 => ".{0,200}",
        1 => prop::collection::vec(any::<u8>(), 0..200)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
    ]
}

/// A TOML value of any type a design or sweep field takes, hostile.
fn toml_value() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => number(),
        3 => string().prop_map(|s| format!("\"{}\"", escape(&s))),
        2 => prop::collection::vec(number(), 0..4).prop_map(|v| format!("[{}]", v.join(", "))),
        1 => prop::collection::vec(string(), 0..3).prop_map(|v| {
            let quoted: Vec<String> = v.iter().map(|s| format!("\"{}\"", escape(s))).collect();
            format!("[{}]", quoted.join(", "))
        }),
        1 => any::<bool>().prop_map(|b| b.to_string()),
        1 => (number(), number())
            .prop_map(|(f, s)| format!("{{ focal_length_mm = {f}, distance_mm = {s} }}")),
        1 => (number(), number()).prop_map(|(a, b)| format!("[[{a}, {b}], [{b}, {a}]]")),
    ]
}

/// A line for a TOML text with keys `keys`: `key = value`, or a table header.
fn toml_line(
    keys: &'static [&'static str],
    headers: &'static [&'static str],
) -> impl Strategy<Value = String> + Clone {
    prop_oneof![
        6 => (select(keys), toml_value()).prop_map(|(k, v)| format!("{k} = {v}")),
        1 => select(headers).prop_map(String::from),
    ]
}

// ---------------------------------------------------------------------------------------------
// What every target asserts of what it parsed.

/// The first `NaN` or `inf` in a `Debug` rendering, as a whole word.
fn non_finite_word(text: &str) -> Option<String> {
    let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
    ["NaN", "inf"].iter().find_map(|w| {
        text.match_indices(w)
            .find(|(i, _)| {
                !word(text[..*i].chars().next_back()) && !word(text[i + w.len()..].chars().next())
            })
            .map(|(i, _)| text[i.saturating_sub(60)..(i + 20).min(text.len())].to_string())
    })
}

/// The design-file keys, which name every design error.
const DESIGN_KEYS: &[&str] = &[
    "name",
    "pitch_um",
    "resolution",
    "tiles",
    "wavelength_nm",
    "illumination",
    "focal_length_mm",
    "eyepiece",
    "eye_box_mm",
    "f_number_min",
    "hogels",
    "depth_range_mm",
    "eye_relief_mm",
    "point_depth_mm",
    "point_x_mm",
    "angular_sampling_ppd",
];

/// A validated design holds finite SI values, its effective SLM exists and is finite, and its
/// report (and, for a few hogels, its layout) holds no NaN or infinity.
fn check_design(design: &Design) -> Result<(), TestCaseError> {
    let mut numbers = vec![
        design.pitch_m,
        design.eye_box_m,
        design.f_number_min,
        design.depth_near_m,
        design.depth_far_m,
        design.angular_sampling_per_rad,
    ];
    numbers.extend(&design.wavelengths_m);
    numbers.extend(design.eye_relief_m);
    numbers.extend(design.point.iter().flat_map(|p| [p.depth_m, p.x_m]));
    numbers.extend(
        design
            .eyepiece
            .iter()
            .flat_map(|e| [e.focal_length_m, e.distance_m]),
    );
    if let Illumination::Spherical { focal_length_m } = design.illumination {
        numbers.push(focal_length_m);
    }
    prop_assert!(numbers.iter().all(|v| v.is_finite()), "{design:?}");
    let eff = design.effective();
    prop_assert!(
        eff.is_ok(),
        "a validated design has no effective SLM: {design:?}"
    );
    let eff = eff.unwrap_or_else(|_| unreachable!());
    let eff_numbers = [
        eff.pitch_m,
        eff.magnification,
        eff.width_m(),
        eff.diagonal_m(),
    ];
    prop_assert!(
        eff_numbers.iter().all(|v| v.is_finite()),
        "{eff:?} of {design:?}"
    );
    // The name is the user's text; it is not a number to scan.
    let named = Design {
        name: "fuzz".into(),
        ..design.clone()
    };
    let report = evaluate(&named);
    let shown = format!("{report:?}");
    prop_assert!(
        non_finite_word(&shown).is_none(),
        "the report of {design:?} holds {:?}",
        non_finite_word(&shown)
    );
    prop_assert!(serde_json::to_string(&report).is_ok());
    if design.hogels.x as u64 * design.hogels.y as u64 <= 64 {
        let layout = format!("{:?}", layout_report(&named));
        prop_assert!(
            non_finite_word(&layout).is_none(),
            "the layout of {design:?} holds {:?}",
            non_finite_word(&layout)
        );
    }
    Ok(())
}

/// A spec is refused with an error naming a design key, or becomes a design that
/// [`check_design`] accepts.
fn check_spec(spec: &DesignSpec) -> Outcome {
    match Design::from_spec(spec) {
        Ok(design) => check_design(&design).map(|()| "valid design"),
        Err(e) => {
            prop_assert!(DESIGN_KEYS.contains(&e.field), "{e} names no design key");
            prop_assert!(!e.reason.is_empty());
            Ok("refused")
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Design TOML and grids.

const DESIGN_SEEDS: &[&str] = &[
    include_str!("../../designs/pluto_plane.toml"),
    include_str!("../../designs/tiled_gaea.toml"),
    "pitch_um = 8.0\nresolution = \"1920x1080\"\n",
    "name = \"converging\"\npitch_um = 3.74\nresolution = \"3840x2160\"\nwavelength_nm = [642.0, 515.0, 442.0]\n\
     illumination = \"spherical\"\nfocal_length_mm = 100.0\neye_box_mm = 10.0\nhogels = \"16x9\"\n\
     point_depth_mm = 200.0\npoint_x_mm = -3.0\nangular_sampling_ppd = 60.0\n\
     [eyepiece]\nfocal_length_mm = 75.0\ndistance_mm = 50.0\n",
];

const DESIGN_HEADERS: &[&str] = &["[eyepiece]", "[base]", "[[eyepiece]]", "["];

/// The design keys, the eyepiece's, and a few a design does not have.
static DESIGN_FILE_KEYS: LazyLock<Vec<&'static str>> = LazyLock::new(|| {
    let mut keys = DESIGN_KEYS.to_vec();
    keys.extend(["distance_mm", "pitch", "slm"]);
    keys
});

fn design_text() -> impl Strategy<Value = String> {
    mutated(
        DESIGN_SEEDS,
        edit(
            DESIGN_FILE_KEYS.as_slice(),
            toml_line(DESIGN_FILE_KEYS.as_slice(), DESIGN_HEADERS),
        ),
        7,
    )
}

/// A design file's text parses or not; what parses is refused by a key or is a sound design,
/// alone and over the prototype (as `--design prototype` with flags combines them).
fn design_property(text: &str) -> Outcome {
    let (result, largest) = largest_allocation(|| -> Outcome {
        let Ok(spec) = DesignSpec::from_toml(text) else {
            return Ok("not a design file");
        };
        let alone = check_spec(&spec)?;
        let over_prototype = check_spec(&DesignSpec::prototype().overlay(&spec))?;
        Ok(match (alone, over_prototype) {
            ("valid design", _) => "valid design",
            (_, "valid design") => "valid over the prototype",
            _ => "refused",
        })
    });
    prop_assert!(largest <= MAX_CASE_ALLOCATION, "allocated {largest} bytes");
    result
}

fn grid_text() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => string(),
        2 => (number(), select(&["x", "X", "×", ",", " x ", "xx", ""][..]), number())
            .prop_map(|(a, s, b)| format!("{a}{s}{b}")),
        1 => ".{0,12}",
    ]
}

fn grid_property(text: &str) -> Outcome {
    match parse_grid("hogels", text) {
        Ok(g) => {
            prop_assert!(g.x >= 1 && g.y >= 1, "{text:?} gave {g:?}");
            let back = parse_grid("hogels", &format!("{}x{}", g.x, g.y));
            prop_assert_eq!(back.ok(), Some(g));
            Ok("grid")
        }
        Err(e) => {
            prop_assert_eq!(e.field, "hogels");
            Ok("refused")
        }
    }
}

#[test]
fn fuzz_design_toml() {
    fuzz("design", short(), design_text(), design_property);
}

#[test]
#[ignore = "long fuzz run: cargo test --release --test it fuzz:: -- --ignored"]
fn fuzz_design_toml_long() {
    fuzz("design", LONG_CASES, design_text(), design_property);
}

#[test]
fn fuzz_grid() {
    fuzz("grid", short(), grid_text(), grid_property);
}

#[test]
#[ignore = "long fuzz run: cargo test --release --test it fuzz:: -- --ignored"]
fn fuzz_grid_long() {
    fuzz("grid", LONG_CASES, grid_text(), grid_property);
}

// ---------------------------------------------------------------------------------------------
// 2. Sweep specs.

const SWEEP_SEEDS: &[&str] = &[
    include_str!("../../sweeps/eye_box_vs_fov.toml"),
    include_str!("../../sweeps/hogel_size.toml"),
    include_str!("../../sweeps/pitch_vs_width.toml"),
    include_str!("../../sweeps/resolution_vs_depth.toml"),
    include_str!("../../sweeps/speed_vs_error.toml"),
];

const SWEEP_HEADERS: &[&str] = &[
    "[base]",
    "[[axes]]",
    "[validate]",
    "[[figures]]",
    "[[figures.panels]]",
    "[figures.panels.filter]",
    "[base.eyepiece]",
];

/// Keys of a sweep spec's tables, and the axis fields (as keys they are unknown).
const SWEEP_KEYS: &[&str] = &[
    "name",
    "title",
    "base_design",
    "base",
    "axes",
    "record",
    "figures",
    "validate",
    "field",
    "values",
    "from",
    "to",
    "steps",
    "scale",
    "min",
    "scenes",
    "methods",
    "tile_hogels",
    "reference_px",
    "sites",
    "tolerance_db",
    "fit",
    "seed",
    "pupil_mm",
    "file",
    "panel_width",
    "height",
    "panels",
    "kind",
    "x",
    "y",
    "z",
    "x_label",
    "log_x",
    "log_y",
    "log_z",
    "contours",
    "divider",
    "catalogue_markers",
    "series",
    "vline",
    "hline",
    "filter",
    "worst_over",
    "pareto",
    "label_columns",
    "highlight",
    "pitch_um",
    "resolution",
    "tiles",
    "wavelength_nm",
    "illumination",
    "focal_length_mm",
    "eye_box_mm",
    "hogels",
    "depth_range_mm",
    "width_mm",
    "hogel_px",
    "slm",
];

static CATALOGUE: LazyLock<Vec<Slm>> = LazyLock::new(catalogue::builtin);

/// Rows whose axis cell is NaN or infinite, refused by the model (see [`sweep_case`]).
static NON_FINITE_AXIS_ROWS: AtomicUsize = AtomicUsize::new(0);

fn report_non_finite_axis_rows() {
    println!(
        "fuzz sweep: {} rows had a non-finite axis value, each refused in its error column",
        NON_FINITE_AXIS_ROWS.load(Ordering::Relaxed)
    );
}

fn sweep_text() -> impl Strategy<Value = String> {
    mutated(
        SWEEP_SEEDS,
        edit(SWEEP_KEYS, toml_line(SWEEP_KEYS, SWEEP_HEADERS)),
        6,
    )
}

/// A sweep spec parses or not; what parses re-serializes (the command line hashes it), and is
/// refused by its part or expands into a plan that [`check_plan`] accepts.
fn sweep_case(text: &str) -> Outcome {
    let Ok(spec) = toml::from_str::<SweepSpec>(text) else {
        return Ok("not a sweep spec");
    };
    let _ = toml::to_string(&spec);
    match Plan::new(spec, CATALOGUE.clone()) {
        Ok(plan) => check_plan(&plan),
        Err(e) => {
            prop_assert!(!e.part.is_empty() && !e.reason.is_empty(), "{e:?}");
            Ok("refused")
        }
    }
}

/// A plan's jobs cover its rows, and its first, middle and last points compute rows of the
/// plan's columns with no NaN or infinity outside the error column.
fn check_plan(plan: &Plan) -> Outcome {
    let columns = plan.columns();
    let points = plan.len();
    prop_assert!(points >= 1 && plan.row_count() >= points);
    let jobs = plan.job_count();
    for job in [0, jobs - 1] {
        let rows = plan.job_rows(job);
        prop_assert!(rows.end <= plan.row_count() && plan.job_of_row(rows.start) == job);
    }
    if plan.validation.is_some() {
        return Ok("validation plan");
    }
    let mut stage = "plan, every row refused";
    let mut indices = vec![0, points / 2, points - 1];
    indices.dedup();
    for index in indices {
        if let Ok(spec) = plan.design_spec(index) {
            check_spec(&spec)?;
        }
        let row = run::compute(plan, index);
        prop_assert_eq!(row.cells.len(), columns.len());
        let (error, cells) = row.cells.split_last().unwrap_or_else(|| unreachable!());
        if error.is_empty() {
            stage = "plan with evaluated rows";
        }
        for (cell, column) in cells.iter().zip(&columns) {
            if non_finite_word(cell).is_none() {
                continue;
            }
            // `Plan::new` takes non-finite explicit axis values (`values = [nan]`, and a linear
            // range from -1e308 to 1e308 overflows to them) though it refuses a non-finite range
            // end; the point's row is refused with the reason, and the axis cell echoes it.
            let refused_axis = plan.fields.contains(column) && !error.is_empty();
            prop_assert!(
                refused_axis,
                "point {index}, column {column}: '{cell}' (error: '{error}')"
            );
            NON_FINITE_AXIS_ROWS.fetch_add(1, Ordering::Relaxed);
        }
    }
    Ok(stage)
}

fn sweep_property(text: &str) -> Outcome {
    let (result, largest) = largest_allocation(|| sweep_case(text));
    prop_assert!(largest <= MAX_CASE_ALLOCATION, "allocated {largest} bytes");
    result
}

#[test]
fn fuzz_sweep_spec() {
    fuzz("sweep", short(), sweep_text(), sweep_property);
    report_non_finite_axis_rows();
}

#[test]
#[ignore = "long fuzz run: cargo test --release --test it fuzz:: -- --ignored"]
fn fuzz_sweep_spec_long() {
    fuzz("sweep", LONG_CASES, sweep_text(), sweep_property);
    report_non_finite_axis_rows();
}

// ---------------------------------------------------------------------------------------------
// 3. OBJ meshes.

const OBJ_SEEDS: &[&str] = &[
    "# a coloured quad and a triangle\nmtllib none.mtl\no quad\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\n\
     v 1 1 0 0 0 1\nv 0 1 0 1 1 1\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nusemtl red\n\
     f 1/1/1 2/2/1 3/3/1 4/3/1\ng tri\nf -4 -3 -2\nl 1 2\n",
    "o plain\nv 0 0 -0.5\nv 1 0 -0.5 1\nv 0 1 -0.5\nv 1 1 -0.6\nvn 0 0 1\ns off\n\
     f 1//1 2//1 3//1\nf 2 4 3\n",
    "v -1e-3 -1e-3 0.3\nv 1e-3 -1e-3 0.3\nv 0 1e-3 0.31\nvt 0.5 0.5 0\nf 1/1 2/1 3/1\n",
];

fn obj_reference() -> impl Strategy<Value = String> {
    let i = || -8i64..9;
    prop_oneof![
        4 => i().prop_map(|a| a.to_string()),
        1 => number(),
        2 => (i(), i()).prop_map(|(a, b)| format!("{a}/{b}")),
        2 => (i(), i()).prop_map(|(a, c)| format!("{a}//{c}")),
        2 => (i(), i(), i()).prop_map(|(a, b, c)| format!("{a}/{b}/{c}")),
        1 => select(&["/", "//", "1/", "1/2/3/4", "-0", "+1", "1.0", "0x1", "#", "1/x"][..])
            .prop_map(String::from),
    ]
}

fn obj_line() -> impl Strategy<Value = String> + Clone {
    let words = |head: &'static str, n: std::ops::Range<usize>| {
        prop::collection::vec(number(), n).prop_map(move |v| format!("{head} {}", v.join(" ")))
    };
    let refs = |head: &'static str, n: std::ops::Range<usize>| {
        prop::collection::vec(obj_reference(), n)
            .prop_map(move |v| format!("{head} {}", v.join(" ")))
    };
    const OTHER: &[&str] = &[
        "o part",
        "g",
        "g a b",
        "s off",
        "s 1",
        "usemtl red",
        "mtllib x.mtl",
        "# c",
        "\\",
        "v",
        "f",
        "p 1",
        "vp 0.5",
        "cstype bezier",
        "curv 0 1 1 2",
        "v 1 2 3 \\",
        "\r",
    ];
    prop_oneof![
        4 => words("v", 0..8),
        1 => words("vt", 0..5),
        1 => words("vn", 0..5),
        4 => refs("f", 0..7),
        1 => refs("l", 0..4),
        1 => select(OTHER).prop_map(String::from),
    ]
}

fn obj_text() -> impl Strategy<Value = String> {
    mutated(OBJ_SEEDS, edit(&["v"], obj_line()), 8)
}

/// An OBJ text is refused with a message naming the file (or its mesh), or is a mesh of
/// finite vertices, triangles within them and colours in [0, 1].
fn obj_case(text: &str) -> Outcome {
    match parse_obj(text, "fuzz.obj") {
        Ok(mesh) => {
            let n = mesh.vertices.len();
            prop_assert!(!mesh.triangles.is_empty());
            prop_assert!(
                mesh.vertices
                    .iter()
                    .all(|v| v.iter().all(|c| c.is_finite()))
            );
            prop_assert!(mesh.triangles.iter().flatten().all(|&i| (i as usize) < n));
            prop_assert!(mesh.check().is_ok(), "{:?}", mesh.check());
            Ok("mesh")
        }
        Err(e) => {
            let message = e.to_string();
            prop_assert!(message.contains("fuzz"), "{message}");
            Ok("refused")
        }
    }
}

fn obj_property(text: &str) -> Outcome {
    let (result, largest) = largest_allocation(|| obj_case(text));
    prop_assert!(largest <= MAX_CASE_ALLOCATION, "allocated {largest} bytes");
    result
}

#[test]
fn fuzz_obj() {
    fuzz("obj", short(), obj_text(), obj_property);
}

#[test]
#[ignore = "long fuzz run: cargo test --release --test it fuzz:: -- --ignored"]
fn fuzz_obj_long() {
    fuzz("obj", LONG_CASES, obj_text(), obj_property);
}

// ---------------------------------------------------------------------------------------------
// 4. `.npy` files.

/// Samples: ordinary, zero, the largest accepted, beyond it, beyond f32, NaN and infinities.
const SAMPLES: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -2.5,
    1e140,
    1.0000001e140,
    1e300,
    1e39,
    f64::MAX,
    f64::MIN_POSITIVE,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// How the header's length field is written.
#[derive(Debug, Clone)]
enum LengthField {
    Exact,
    Value(u32),
    Off(i8),
}

/// What follows the header.
#[derive(Debug, Clone)]
enum DataEdit {
    Keep,
    Truncate(usize),
    Extend(Vec<u8>),
    Replace(Vec<u8>),
}

/// A `.npy` file written by [`npy::write`], then taken apart: its header text edited, its
/// version, length field and data changed, bytes flipped, cut and inserted.
#[derive(Debug, Clone)]
struct NpyCase {
    kind: NpyType,
    rows: usize,
    samples: Vec<f64>,
    header_edits: Vec<Edit>,
    major: u8,
    length: LengthField,
    data: DataEdit,
    flip: Option<(usize, u8)>,
    cut: Option<usize>,
}

impl NpyCase {
    fn bytes(&self) -> Vec<u8> {
        let values: Vec<Complex64> = self
            .samples
            .chunks_exact(2)
            .map(|p| Complex64::new(p[0], p[1]))
            .collect();
        let n = values.len();
        let (rows, columns) = match n {
            0 => (self.rows % 3, 0),
            _ => {
                let most = self.rows.clamp(1, n);
                let rows = (1..=most).rev().find(|r| n.is_multiple_of(*r)).unwrap_or(1);
                (rows, n / rows)
            }
        };
        let written = npy::write(&values, rows, columns, self.kind);
        let header_len = u16::from_le_bytes([written[8], written[9]]) as usize;
        let header = String::from_utf8_lossy(&written[10..10 + header_len]).into_owned();
        let header = apply(&header, &self.header_edits);
        let mut data = written[10 + header_len..].to_vec();
        match &self.data {
            DataEdit::Keep => {}
            DataEdit::Truncate(k) => data.truncate(k % (data.len() + 1)),
            DataEdit::Extend(b) => data.extend_from_slice(b),
            DataEdit::Replace(b) => data = b.clone(),
        }
        let len = match self.length {
            LengthField::Exact => header.len() as u32,
            LengthField::Value(v) => v,
            LengthField::Off(d) => (header.len() as i64 + d as i64).max(0) as u32,
        };
        let mut out = b"\x93NUMPY".to_vec();
        out.extend_from_slice(&[self.major, 0]);
        if self.major == 1 {
            out.extend_from_slice(&(len as u16).to_le_bytes());
        } else {
            out.extend_from_slice(&len.to_le_bytes());
        }
        out.extend_from_slice(header.as_bytes());
        out.extend_from_slice(&data);
        if let Some((at, xor)) = self.flip {
            let n = out.len();
            out[at % n] ^= xor;
        }
        if let Some(at) = self.cut {
            out.truncate(at % (out.len() + 1));
        }
        out
    }
}

fn npy_case() -> impl Strategy<Value = NpyCase> {
    let header_edit = prop_oneof![
        4 => (any::<usize>(), number()).prop_map(|(n, s)| Edit::Number(n, s)),
        2 => (any::<usize>(), select(&[
            "'<c16'", "'<c8'", "'<f8'", "'>c16'", "'|c16'", "<c16", "'<c32'", "'fortran_order': True",
            "'shape': ()", "'shape': (3,)", "'shape': (2, 3, 4)", "'shape': (1000000, 1000000)",
            "'shape': (18446744073709551615, 2)", "'shape': (4294967296, 4294967296)",
            "'shape': (abc, 2)", "(", ")", "{", "}", "'", ",", "\n", "\u{0}",
        ][..])).prop_map(|(n, s)| Edit::Insert(n, s.to_string())),
        1 => (any::<usize>(), 1usize..20).prop_map(|(n, k)| Edit::Delete(n, k)),
        1 => any::<usize>().prop_map(Edit::Truncate),
    ];
    let length = prop_oneof![
        16 => Just(LengthField::Exact),
        1 => any::<u32>().prop_map(LengthField::Value),
        1 => (0u32..300).prop_map(LengthField::Value),
        2 => any::<i8>().prop_map(LengthField::Off),
    ];
    let data = prop_oneof![
        16 => Just(DataEdit::Keep),
        1 => any::<usize>().prop_map(DataEdit::Truncate),
        1 => prop::collection::vec(any::<u8>(), 1..40).prop_map(DataEdit::Extend),
        1 => prop::collection::vec(any::<u8>(), 0..300).prop_map(DataEdit::Replace),
    ];
    // Mostly ordinary samples, so that a file is often read whole; one special one refuses it.
    let sample = prop_oneof![
        60 => -10.0f64..10.0,
        2 => select(SAMPLES),
        1 => any::<u64>().prop_map(f64::from_bits),
    ];
    (
        select(&[NpyType::Complex128, NpyType::Complex64][..]),
        0usize..9,
        prop::collection::vec(sample, 0..64),
        prop::collection::vec(header_edit, 0..3),
        prop_oneof![8 => Just(1u8), 1 => select(&[0u8, 2, 3, 4, 255][..])],
        length,
        data,
        prop::option::weighted(0.2, (any::<usize>(), 1u8..=255)),
        prop::option::weighted(0.1, any::<usize>()),
    )
        .prop_map(
            |(kind, rows, samples, header_edits, major, length, data, flip, cut)| NpyCase {
                kind,
                rows,
                samples,
                header_edits,
                major,
                length,
                data,
                flip,
                cut,
            },
        )
}

fn npy_bytes() -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![
        12 => npy_case().prop_map(|c| c.bytes()),
        1 => prop::collection::vec(any::<u8>(), 0..200),
        1 => prop::collection::vec(any::<u8>(), 0..200).prop_map(|tail| {
            let mut b = b"\x93NUMPY\x01\x00".to_vec();
            b.extend(tail);
            b
        }),
    ]
}

/// A token of a header dictionary: a quoted string, a word (`True`, `123`), or punctuation.
#[derive(Debug, PartialEq)]
enum Token<'a> {
    Quoted(&'a str),
    Word(&'a str),
    Mark(char),
}

fn tokens(text: &str) -> Option<Vec<Token<'_>>> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if c.is_ascii_whitespace() {
            rest = &rest[1..];
        } else if "{}():,".contains(c) {
            out.push(Token::Mark(c));
            rest = &rest[1..];
        } else if c == '\'' || c == '"' {
            let end = rest[1..].find(c)? + 1;
            out.push(Token::Quoted(&rest[1..end]));
            rest = &rest[end + 1..];
        } else if c.is_ascii_alphanumeric() || c == '_' {
            let end = rest
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(rest.len());
            out.push(Token::Word(&rest[..end]));
            rest = &rest[end..];
        } else {
            return None;
        }
    }
    Some(out)
}

/// The slow twin of the header reader: the header text as the Python literal `numpy.load`
/// evaluates, tokenized; `Some((type, rows, columns))` exactly when it is a dictionary of the
/// keys `descr` (`c16`, `c8`, `f8` or `f4`, either byte order), `fortran_order` (`False` or
/// `True`) and `shape` (two whole numbers), each once, in any order, with or without trailing
/// commas.
fn strict_header(text: &str) -> Option<(NpyType, usize, usize)> {
    use Token::{Mark, Quoted, Word};
    let t = tokens(text)?;
    let inner = t.strip_prefix(&[Mark('{')])?.strip_suffix(&[Mark('}')])?;
    let (mut kind, mut fortran, mut shape) = (None, None, None);
    let mut rest = inner;
    while !rest.is_empty() {
        let [Quoted(key), Mark(':'), after @ ..] = rest else {
            return None;
        };
        let value_len = match after.first()? {
            Mark('(') => after.iter().position(|t| *t == Mark(')'))? + 1,
            _ => 1,
        };
        let value = &after[..value_len];
        match (*key, value) {
            ("descr", [Quoted(d)]) if kind.is_none() => {
                // Either byte order; complex128 and float64 phase maps read as complex128,
                // complex64 and float32 as complex64.
                kind = Some(match d.strip_prefix(['<', '>'])? {
                    "c16" | "f8" => NpyType::Complex128,
                    "c8" | "f4" => NpyType::Complex64,
                    _ => return None,
                });
            }
            ("fortran_order", [Word("False" | "True")]) if fortran.is_none() => fortran = Some(()),
            ("shape", [Mark('('), Word(r), Mark(','), Word(c), tail @ ..])
                if shape.is_none() && matches!(tail, [Mark(')')] | [Mark(','), Mark(')')]) =>
            {
                let whole = |w: &str| {
                    w.bytes()
                        .all(|b| b.is_ascii_digit())
                        .then(|| w.parse::<usize>().ok())?
                };
                shape = Some((whole(r)?, whole(c)?));
            }
            _ => return None,
        }
        rest = match &after[value_len..] {
            [] => &[],
            [Mark(','), tail @ ..] => tail,
            _ => return None,
        };
    }
    let (rows, columns) = shape?;
    fortran?;
    Some((kind?, rows, columns))
}

/// The header text of a `.npy` file, as the format lays it out.
fn header_text(bytes: &[u8]) -> Option<&str> {
    let (major, rest) = (*bytes.get(6)?, bytes.get(8..)?);
    let (len, start) = match major {
        1 => (
            u16::from_le_bytes([*rest.first()?, *rest.get(1)?]) as usize,
            10usize,
        ),
        2 | 3 => (
            u32::from_le_bytes(rest.get(..4)?.try_into().ok()?) as usize,
            12,
        ),
        _ => return None,
    };
    (bytes.get(..6)? == b"\x93NUMPY")
        .then(|| std::str::from_utf8(bytes.get(start..start.checked_add(len)?)?).ok())?
}

/// A `.npy` file is refused, or read into exactly its shape's finite samples; either way
/// nothing allocated is larger than what the bytes hold (a header's shape is checked against
/// the data before anything is sized by it). The header reader agrees with its strict twin:
/// it reads what the twin reads, as the same type and shape, and refuses what it refuses.
fn npy_property(bytes: &[u8]) -> Outcome {
    let ((header, read), largest) = largest_allocation(|| (npy::header(bytes), npy::read(bytes)));
    let bound = 2 * bytes.len() + (64 << 10);
    prop_assert!(
        largest <= bound,
        "allocated {largest} bytes for {} bytes",
        bytes.len()
    );
    let strict = header_text(bytes).and_then(strict_header);
    prop_assert_eq!(
        header.as_ref().ok().map(|h| (h.kind, h.rows, h.columns)),
        strict,
        "header {:?}",
        header_text(bytes)
    );
    if let Ok(h) = header {
        prop_assert!(h.data_start <= bytes.len());
    }
    let Ok((values, rows, columns)) = read else {
        return Ok(if header.is_ok() {
            "header, data refused"
        } else {
            "refused"
        });
    };
    let h = header.map_err(|e| TestCaseError::fail(format!("read but no header: {e}")))?;
    prop_assert_eq!((h.rows, h.columns), (rows, columns));
    prop_assert_eq!(Some(values.len()), rows.checked_mul(columns));
    prop_assert!(
        values
            .iter()
            .all(|z| z.re.abs() <= npy::MAX_SAMPLE_ABS && z.im.abs() <= npy::MAX_SAMPLE_ABS)
    );
    Ok("read")
}

#[test]
fn fuzz_npy() {
    fuzz("npy", short(), npy_bytes(), npy_property);
}

#[test]
#[ignore = "long fuzz run: cargo test --release --test it fuzz:: -- --ignored"]
fn fuzz_npy_long() {
    fuzz("npy", LONG_CASES, npy_bytes(), npy_property);
}

// ---------------------------------------------------------------------------------------------
// 5. The renderer configuration.

/// `results/explore/renderer.json` with the design's hogel grid cut to 4x4 and the layout
/// recomputed for it, so that a case stays cheap (the file holds 2304 hogels, 2 MB) and the
/// seed still passes `check_derived`. Every other field is the file's, whatever they are.
static RENDERER_SEED: LazyLock<Value> = LazyLock::new(|| {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("results/explore/renderer.json");
    let text = std::fs::read_to_string(&path).expect("the exported renderer.json is in the tree");
    let mut seed: Value = serde_json::from_str(&text).expect("renderer.json is JSON");
    seed["design"]["hogels"] = json!("4x4");
    let spec: DesignSpec = serde_json::from_value(seed["design"].clone()).expect("a design spec");
    let design = Design::from_spec(&spec).expect("the exported design is valid");
    seed["layout"] = serde_json::to_value(layout_report(&design)).expect("a layout serializes");
    seed
});

/// Every key of the seed, and two a newer tool writes.
static RENDERER_KEYS: LazyLock<Vec<String>> = LazyLock::new(|| {
    fn walk(v: &Value, keys: &mut Vec<String>) {
        match v {
            Value::Object(map) => map.iter().for_each(|(k, v)| {
                keys.push(k.clone());
                walk(v, keys);
            }),
            Value::Array(items) => items.iter().for_each(|v| walk(v, keys)),
            _ => {}
        }
    }
    let mut keys = vec!["timing".to_string(), "content_sha256".to_string()];
    walk(&RENDERER_SEED, &mut keys);
    keys.sort();
    keys.dedup();
    keys
});

/// One edit of the seed's JSON tree. `shallow` picks among the nodes outside the hogel list
/// and the recorded report (which hold most of the nodes) so that the fields `request` and
/// `check_derived` read are hit as often as the layout's numbers.
#[derive(Debug, Clone)]
enum JsonEdit {
    /// Replace a node by one of its own kind: a number by the number, a string by the string,
    /// a bool by its negation; an array gets the number appended.
    Like(usize, bool, Value, String),
    Replace(usize, bool, Value),
    Remove(usize, bool),
    Insert(usize, bool, usize, Value),
}

/// JSON pointers of the nodes of `v` in pre-order.
fn pointers(v: &Value, at: String, shallow: bool, out: &mut Vec<String>) {
    if shallow && (at.starts_with("/layout/hogels/") || at.starts_with("/validation/report/")) {
        return;
    }
    match v {
        Value::Object(map) => map
            .iter()
            .for_each(|(k, v)| pointers(v, format!("{at}/{k}"), shallow, out)),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .for_each(|(i, v)| pointers(v, format!("{at}/{i}"), shallow, out)),
        _ => {}
    }
    out.push(at);
}

fn apply_json(seed: &Value, edits: &[JsonEdit]) -> Value {
    let mut v = seed.clone();
    for e in edits {
        let (&JsonEdit::Like(n, shallow, _, _)
        | &JsonEdit::Replace(n, shallow, _)
        | &JsonEdit::Remove(n, shallow)
        | &JsonEdit::Insert(n, shallow, _, _)) = e;
        let mut all = Vec::new();
        pointers(&v, String::new(), shallow, &mut all);
        let at = all[n % all.len()].clone();
        match e {
            JsonEdit::Like(_, _, number, text) => match v.pointer_mut(&at) {
                Some(node @ Value::Number(_)) => *node = number.clone(),
                Some(node @ Value::String(_)) => *node = Value::String(text.clone()),
                Some(Value::Bool(b)) => *b = !*b,
                Some(Value::Array(items)) => items.push(number.clone()),
                _ => {}
            },
            JsonEdit::Replace(_, _, with) => {
                if let Some(node) = v.pointer_mut(&at) {
                    *node = with.clone();
                }
            }
            JsonEdit::Remove(..) => {
                let (parent, last) = at.rsplit_once('/').unwrap_or(("", ""));
                match v.pointer_mut(parent) {
                    Some(Value::Object(map)) => {
                        map.remove(last);
                    }
                    Some(Value::Array(items)) => {
                        if let Ok(i) = last.parse::<usize>()
                            && i < items.len()
                        {
                            items.remove(i);
                        }
                    }
                    _ => {}
                }
            }
            JsonEdit::Insert(_, _, key, with) => {
                if let Some(Value::Object(map)) = v.pointer_mut(&at) {
                    let key = &RENDERER_KEYS[key % RENDERER_KEYS.len()];
                    map.insert(key.clone(), with.clone());
                }
            }
        }
    }
    v
}

/// JSON numbers: zeros, extremes, the smallest subnormal, integers past u32 and i64.
const JSON_NUMBERS: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    2.0,
    16.0,
    100.0,
    1e9,
    1e12,
    1e308,
    -1e308,
    5e-324,
    1e-300,
    4294967296.0,
    1.8446744073709552e19,
];

fn json_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        1 => Just(Value::Null),
        1 => any::<bool>().prop_map(Value::Bool),
        4 => select(JSON_NUMBERS).prop_map(|v| json!(v)),
        2 => any::<i64>().prop_map(|v| json!(v)),
        1 => any::<u64>().prop_map(|v| json!(v)),
        2 => (0u64..300).prop_map(|v| json!(v)),
        3 => string().prop_map(Value::String),
        1 => prop::collection::vec(select(JSON_NUMBERS), 0..4).prop_map(|v| json!(v)),
        1 => Just(json!([])),
        1 => Just(json!({})),
    ]
}

fn json_edit() -> impl Strategy<Value = JsonEdit> {
    let shallow = prop::bool::weighted(0.8);
    let like_number = prop_oneof![
        3 => select(JSON_NUMBERS).prop_map(|v| json!(v)),
        1 => any::<i64>().prop_map(|v| json!(v)),
        2 => (0u64..300).prop_map(|v| json!(v)),
        2 => (0.0f64..2000.0).prop_map(|v| json!(v)),
    ];
    prop_oneof![
        6 => (any::<usize>(), shallow, like_number, string())
            .prop_map(|(n, s, v, t)| JsonEdit::Like(n, s, v, t)),
        2 => (any::<usize>(), shallow, json_value())
            .prop_map(|(n, s, v)| JsonEdit::Replace(n, s, v)),
        2 => (any::<usize>(), shallow).prop_map(|(n, s)| JsonEdit::Remove(n, s)),
        1 => (any::<usize>(), shallow, any::<usize>(), json_value())
            .prop_map(|(n, s, k, v)| JsonEdit::Insert(n, s, k, v)),
    ]
}

fn renderer_text() -> impl Strategy<Value = String> {
    let text_edit = prop_oneof![
        4 => (any::<usize>(), number()).prop_map(|(n, s)| Edit::Number(n, s)),
        1 => any::<usize>().prop_map(Edit::Truncate),
        1 => (any::<usize>(), "[\\[\\]{}:,\" 0-9a-z\\\\]{1,4}").prop_map(|(n, s)| Edit::Insert(n, s)),
        1 => (any::<usize>(), 1usize..20).prop_map(|(n, k)| Edit::Delete(n, k)),
    ];
    prop_oneof![
        12 => (
            prop::collection::vec(json_edit(), 0..5),
            any::<bool>(),
            prop::option::weighted(0.2, text_edit),
        )
            .prop_map(|(edits, pretty, text_edit)| {
                let v = apply_json(&RENDERER_SEED, &edits);
                let text = if pretty {
                    serde_json::to_string_pretty(&v)
                } else {
                    serde_json::to_string(&v)
                };
                apply(&text.unwrap_or_default(), text_edit.as_slice())
            }),
        1 => ".{0,200}",
    ]
}

/// A configuration's errors read `field: reason`.
fn names_a_field(message: &str) -> bool {
    message.split_once(": ").is_some_and(|(field, reason)| {
        !field.is_empty() && !field.contains(' ') && !reason.is_empty()
    })
}

/// A renderer configuration parses or not; what parses is refused by a field or gives a
/// validation request of finite numbers; its design is sound or refused by its key; and, for
/// designs of at most [`MAX_DERIVED_HOGELS`], `check_derived` passes or names a field.
fn renderer_case(text: &str) -> Outcome {
    let Ok(config) = serde_json::from_str::<RendererConfig>(text) else {
        return Ok("not a configuration");
    };
    let mut stage = "request refused";
    match config.request() {
        Ok(request) => {
            let p = &request.plan;
            prop_assert_eq!(p.methods.len(), 1);
            prop_assert!(p.tolerance_psnr_db.is_finite());
            // A positive `pupil_mm` as small as 5e-324 becomes 0 m; the validation refuses it
            // (`pupil_mm: must be an eye's pupil`) before any work.
            prop_assert!(p.pupil_diameter_m.is_finite() && p.pupil_diameter_m >= 0.0);
            prop_assert!(
                p.focus_depths_m
                    .iter()
                    .flatten()
                    .all(|z| z.is_finite() && *z > 0.0)
            );
            stage = "request";
        }
        Err(e) => prop_assert!(names_a_field(&e.to_string()), "{e}"),
    }
    check_spec(&config.design)?;
    if let Ok(design) = Design::from_spec(&config.design)
        && design.hogels.x as u64 * design.hogels.y as u64 <= MAX_DERIVED_HOGELS
    {
        match config.check_derived() {
            Ok(()) => stage = "request, derived fields agree",
            Err(e) => prop_assert!(names_a_field(&e.to_string()), "{e}"),
        }
    }
    Ok(stage)
}

/// `check_derived` builds the design's whole hogel layout before it compares anything, with
/// no bound of its own on the hogel count (518,400 hogels take 1.7 s and 1.1 GB; a design may
/// have 10^12), so the target calls it only up to this many. Below it a case stays under a
/// few milliseconds.
const MAX_DERIVED_HOGELS: u64 = 4096;

fn renderer_property(text: &str) -> Outcome {
    let (result, largest) = largest_allocation(|| renderer_case(text));
    prop_assert!(largest <= MAX_CASE_ALLOCATION, "allocated {largest} bytes");
    result
}

#[test]
fn fuzz_renderer_config() {
    fuzz("renderer", short(), renderer_text(), renderer_property);
}

#[test]
#[ignore = "long fuzz run: cargo test --release --test it fuzz:: -- --ignored"]
fn fuzz_renderer_config_long() {
    fuzz("renderer", LONG_CASES, renderer_text(), renderer_property);
}

// ---------------------------------------------------------------------------------------------
// 6. The design flags of the command line.

/// `holodesign model`'s arguments, as the binary declares them.
#[derive(Debug, Parser)]
#[command(name = "holodesign", allow_negative_numbers = true)]
struct ModelFlags {
    #[command(flatten)]
    design: design_args::DesignArgs,
    #[arg(long)]
    json: bool,
    #[arg(long)]
    check: bool,
}

const NUMERIC_FLAGS: &[&str] = &[
    "--pitch-um",
    "--focal-length-mm",
    "--eye-box-mm",
    "--f-number-min",
    "--eye-relief-mm",
    "--point-depth-mm",
    "--point-x-mm",
    "--angular-sampling-ppd",
];

const LIST_FLAGS: &[&str] = &["--wavelength-nm", "--eyepiece-mm", "--depth-range-mm"];

/// A flag's value: [`number`], or as often a magnitude a design might have.
fn flag_number() -> impl Strategy<Value = String> {
    prop_oneof![
        1 => number(),
        1 => (0.1f64..1000.0).prop_map(|v| format!("{v:.3}")),
    ]
}

const GRID_FLAGS: &[&str] = &["--resolution", "--tiles", "--hogels"];

const DESIGN_NAMES: &[&str] = &[
    "prototype",
    concat!(env!("CARGO_MANIFEST_DIR"), "/designs/pluto_plane.toml"),
    concat!(env!("CARGO_MANIFEST_DIR"), "/designs/tiled_gaea.toml"),
    "no-such-design",
    "",
];

/// Arguments after `model`: numeric, list and grid flags with hostile values, over a built-in
/// or file design or none, now and then a flag glued to its value, repeated or unknown.
fn model_args() -> impl Strategy<Value = Vec<String>> {
    let flag = prop_oneof![
        6 => (select(NUMERIC_FLAGS), flag_number()).prop_map(|(f, v)| vec![f.to_string(), v]),
        3 => (select(LIST_FLAGS), prop::collection::vec(flag_number(), 0..4))
            .prop_map(|(f, v)| vec![f.to_string(), v.join(",")]),
        3 => (select(GRID_FLAGS), grid_text()).prop_map(|(f, v)| vec![f.to_string(), v]),
        1 => select(&["plane", "spherical", "Spherical", "", "both"][..])
            .prop_map(|v| vec!["--illumination".to_string(), v.to_string()]),
        3 => select(DESIGN_NAMES).prop_map(|d| vec!["--design".to_string(), d.to_string()]),
        1 => Just(vec!["--no-eyepiece".to_string()]),
        1 => string().prop_map(|n| vec!["--name".to_string(), n]),
        1 => (select(NUMERIC_FLAGS), number()).prop_map(|(f, v)| vec![format!("{f}={v}")]),
        1 => select(&["--json", "--check", "--unknown", "-", "--pitch-um"][..])
            .prop_map(|f| vec![f.to_string()]),
    ];
    prop::collection::vec(flag, 0..7).prop_map(|flags| flags.concat())
}

/// Arguments parse or are a usage error (exit 2); what parses is refused by a design key (or
/// as a design file or name), or is a design [`check_design`] accepts.
fn cli_property(args: &[String]) -> Outcome {
    let argv = std::iter::once("model".to_string()).chain(args.iter().cloned());
    let flags = match ModelFlags::try_parse_from(argv) {
        Ok(flags) => flags,
        Err(e) => {
            prop_assert_eq!(e.exit_code(), 2, "{}", e);
            return Ok("usage error");
        }
    };
    match flags.design.design() {
        Ok(design) => check_design(&design).map(|()| "valid design"),
        Err(e) => {
            let message = format!("{e:#}");
            let field = message.split(':').next().unwrap_or_default();
            prop_assert!(
                DESIGN_KEYS.contains(&field)
                    || field == "design"
                    || field.starts_with("design file"),
                "{message}"
            );
            Ok("refused")
        }
    }
}

#[test]
fn fuzz_cli_flags() {
    fuzz("cli", short(), model_args(), cli_property);
}

#[test]
#[ignore = "long fuzz run: cargo test --release --test it fuzz:: -- --ignored"]
fn fuzz_cli_flags_long() {
    fuzz("cli", LONG_CASES, model_args(), cli_property);
}

/// The same arguments through the built binary, as JSON or as the table: exit 0 or 1 with a
/// finite report on stdout, or 2 with `error:` on stderr and nothing on stdout; never a panic.
fn binary_property(case: &(Vec<String>, bool)) -> Outcome {
    let (args, json) = case;
    let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_holodesign"));
    command.args(["model", "--check"]).args(args);
    if *json {
        command.arg("--json");
    }
    let out = command
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|e| TestCaseError::fail(format!("the binary did not start: {e}")))?;
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    let code = out.status.code();
    prop_assert!(!stderr.contains("panicked"), "{stderr}");
    match code {
        Some(0 | 1) => {
            // The design's name is the user's text, printed as given: not a number to scan.
            let names = args
                .windows(2)
                .filter(|w| w[0] == "--name" && !w[1].is_empty());
            let numbers = names.fold(stdout.to_string(), |out, w| out.replace(&w[1], "name"));
            prop_assert!(non_finite_word(&numbers).is_none(), "{stdout}");
            if *json {
                let parsed = serde_json::from_str::<Value>(&stdout);
                prop_assert!(parsed.is_ok(), "{stdout}");
            }
            Ok(if code == Some(0) { "exit 0" } else { "exit 1" })
        }
        Some(2) => {
            prop_assert!(stdout.is_empty() && stderr.starts_with("error"), "{stderr}");
            Ok("exit 2")
        }
        other => Err(TestCaseError::fail(format!("exit {other:?}: {stderr}"))),
    }
}

/// [`model_args`] without NUL, which no process argument can hold.
fn binary_case() -> impl Strategy<Value = (Vec<String>, bool)> {
    let args = model_args().prop_map(|v| v.iter().map(|s| s.replace('\0', "")).collect());
    (args, any::<bool>())
}

#[test]
fn fuzz_cli_binary() {
    // A process per case: a tenth of the other targets' cases.
    let cases = short_cases(SHORT_BINARY_CASES, 10);
    fuzz("cli-binary", cases, binary_case(), binary_property);
}

#[test]
#[ignore = "long fuzz run: cargo test --release --test it fuzz:: -- --ignored"]
fn fuzz_cli_binary_long() {
    fuzz(
        "cli-binary",
        LONG_BINARY_CASES,
        binary_case(),
        binary_property,
    );
}

// ---------------------------------------------------------------------------------------------
// The seeds are valid inputs, so that edits of them reach past the parsers.

#[test]
fn every_seed_is_a_valid_input() {
    for text in DESIGN_SEEDS {
        let spec = DesignSpec::from_toml(text).unwrap();
        check_design(&Design::from_spec(&spec).unwrap()).unwrap();
    }
    for text in SWEEP_SEEDS {
        let spec: SweepSpec = toml::from_str(text).unwrap();
        Plan::new(spec, CATALOGUE.clone()).unwrap();
        assert_eq!(
            sweep_case(text).unwrap(),
            if text.contains("[validate]") {
                "validation plan"
            } else {
                "plan with evaluated rows"
            }
        );
    }
    for text in OBJ_SEEDS {
        parse_obj(text, "seed.obj").unwrap();
    }
    let values = [Complex64::new(1.0, -2.0); 6];
    for kind in [NpyType::Complex128, NpyType::Complex64] {
        npy::read(&npy::write(&values, 2, 3, kind)).unwrap();
    }
    let config: RendererConfig = serde_json::from_value(RENDERER_SEED.clone()).unwrap();
    config.request().unwrap();
    config.check_derived().unwrap();
}

// ---------------------------------------------------------------------------------------------
// Inputs the fuzz targets found, kept as named cases.

/// The design target: a positive number small enough that its conversion to SI underflows to
/// zero (5e-324 nm is 0 m) gave a design with a 0 m wavelength, an infinite focal length and
/// an infinite eye relief in its report (the renderer target found the same through the
/// configuration's design).
#[test]
fn a_number_that_underflows_in_si_units_is_refused_by_name() {
    let cases = [
        ("wavelength_nm = [5e-324]", "wavelength_nm"),
        ("wavelength_nm = [5e-324, 515.0, 442.0]", "wavelength_nm"),
        ("pitch_um = 1e-320", "pitch_um"),
        ("eye_box_mm = 1e-300", "eye_box_mm"),
        ("angular_sampling_ppd = 5e-324", "angular_sampling_ppd"),
    ];
    for (line, field) in cases {
        let pitch = if field == "pitch_um" {
            ""
        } else {
            "pitch_um = 8.0\n"
        };
        let text = format!("{line}\n{pitch}resolution = \"1920x1080\"\n");
        let err = Design::from_spec(&DesignSpec::from_toml(&text).unwrap()).unwrap_err();
        assert_eq!(err.field, field, "{line}: {err}");
        assert!(err.reason.contains("out of range"), "{err}");
        design_property(&text).unwrap();
    }
}

/// Found by reading `wavelengths_m`'s checks while fuzzing: a design file of 200,000 distinct
/// wavelengths (1.5 MB) took 45 s and 450 MB in `model`, each wavelength compared with every
/// other. It is refused by its count.
#[test]
fn a_design_of_too_many_wavelengths_is_refused_by_count() {
    let spec = DesignSpec {
        wavelength_nm: Some((0..200_000).map(|k| 400.0 + k as f64).collect()),
        pitch_um: Some(1000.0),
        ..DesignSpec::prototype()
    };
    let err = Design::from_spec(&spec).unwrap_err();
    assert_eq!(err.field, "wavelength_nm");
    assert!(err.reason.contains("more than 64"), "{err}");
}

/// The `.npy` target, against its strict twin: the header reader took the first `shape` of a
/// header that had two, a dictionary cut before its end, and junk after the shape; it took
/// `'fortran_order':True` without its space as C order, and a complex dtype named under any
/// key as the descr. Each is refused now; numpy's own layout is still read, and Fortran order
/// is read as such.
#[test]
fn a_npy_header_is_read_whole_or_refused() {
    let with_header = |header: &str| {
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
        bytes.extend_from_slice(header.as_bytes());
        bytes.extend_from_slice(&[0u8; 16]);
        bytes
    };
    let refused = [
        "{'descr': '<c16''shape': (1000000, 1000000), 'fortran_order': False, 'shape': (1, 1), }",
        "{'descr': '<c16', 'fortran_order': False, 'shape': (1, 1), 'shape': (2, 2)}",
        "{'descr': '<c16', 'fortran_order': False, 'shape': (1, 1",
        "{'descr': '<c16', 'fortran_order': False, 'shape': (1, 1)'<c16', }",
        "{'descr': '<f8', 'kind': '<c16', 'fortran_order': False, 'shape': (1, 1), }",
        "{'descr': '<c16', 'fortran_order': False, 'shape': (1, abc, 1), }",
        "{'descr': '<c16', 'shape': (1, 1), }",
    ];
    for header in refused {
        let bytes = with_header(header);
        assert!(npy::read(&bytes).is_err(), "{header}");
        assert_eq!(strict_header(header), None, "{header}");
        npy_property(&bytes).unwrap();
    }
    let read = [
        "{'descr': '<c16', 'fortran_order': False, 'shape': (1, 1), }          \n",
        "{\"shape\": (1,1), \"fortran_order\": False, \"descr\": \"<c16\"}",
        "{ 'fortran_order' : False , 'descr' : '<c16' , 'shape' : ( 1 , 1 , ) , }",
        // Fortran order, read since other tools write it (once refused; before that, read
        // as C order when written without its space).
        "{'descr': '<c16', 'fortran_order':True, 'shape': (1, 1), }",
    ];
    for header in read {
        let bytes = with_header(header);
        assert_eq!(
            npy::read(&bytes).map(|(_, r, c)| (r, c)),
            Ok((1, 1)),
            "{header}"
        );
        npy_property(&bytes).unwrap();
    }
}

/// A header announcing 10^12 samples before 100 bytes of data is refused before anything is
/// sized by its shape.
#[test]
fn a_npy_shape_beyond_its_data_is_refused_without_allocating() {
    let mut bytes = npy::write(&[], 0, 0, NpyType::Complex128);
    let text = String::from_utf8_lossy(&bytes[10..]).into_owned();
    let text = text.replacen("(0, 0)", "(1000000, 1000000)", 1);
    let text = format!("{:<width$}\n", text.trim_end(), width = text.len() - 1);
    bytes.truncate(10);
    bytes.extend_from_slice(text.as_bytes());
    bytes.extend_from_slice(&[0u8; 100]);
    let (result, largest) = largest_allocation(|| npy::read(&bytes));
    let err = result.unwrap_err();
    assert!(err.0.contains("does not match the shape"), "{err}");
    assert!(largest < 4096, "allocated {largest} bytes");
}

/// A `hogel_px` sweep multiplied the resolution by the tiles in u32 unchecked: 3840 ×
/// 2,000,000 overflowed (a debug build panicked, a release build wrapped); it is refused by
/// its axis now.
#[test]
fn hogel_px_over_two_million_tiles_overflows() {
    for values in ["\"divisors\"", "[4]"] {
        let text = format!(
            "title = \"t\"\nbase_design = \"prototype\"\nrecord = [\"fov_deg\"]\n\
             [base]\ntiles = \"2000000x1\"\n[[axes]]\nfield = \"hogel_px\"\nvalues = {values}\n"
        );
        let spec: SweepSpec = toml::from_str(&text).unwrap();
        if let Ok(plan) = Plan::new(spec, CATALOGUE.clone()) {
            let _ = run::compute(&plan, 0);
        }
    }
}
