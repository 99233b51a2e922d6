//! Writes a study's results: the table as Markdown (for people), CSV (for spreadsheets) and
//! JSON (for scripts), and a scatter plot of one column against another as SVG and PNG.
//!
//! Every file is rendered in memory first, so a bad table or plot spec fails before anything
//! is written, and each is then written atomically (`output::write_atomically`). The plot's
//! text is drawn with DejaVu Sans, embedded in the binary (assets/fonts/, licence beside it),
//! so the PNG looks the same on every machine; the SVG names the `sans-serif` family.

use crate::error::{Error, Result};
use crate::output::write_atomically;
use plotters::coord::combinators::{BindKeyPoints, IntoLogRange};
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};

/// One measured quantity: its name and unit, e.g. `("GPU time", "ms")`. An empty unit is
/// left out of headers and axis titles.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: String,
    pub unit: String,
}

/// One configuration of the study (e.g. a filter mode) with one value per column.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub label: String,
    pub values: Vec<f64>,
}

/// A study's results. Every row has exactly one value per column; values may be non-finite
/// (an identical image's PSNR is infinite): they are written as `inf`/`NaN` in Markdown and
/// CSV, as `null` in JSON, and left out of the plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub title: String,
    pub columns: Vec<Column>,
    pub rows: Vec<Row>,
}

/// Which columns to plot, y against x, one labelled point per row. Rows with a non-finite (or
/// beyond 1e300) value in either column are left out, and so, on a log axis, are those whose
/// value on it is zero or negative.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotSpec {
    pub x_column: usize,
    pub y_column: usize,
    pub log_x: bool,
    pub log_y: bool,
    pub title: String,
}

/// The size of the plot in pixels (the PNG) and in SVG user units.
pub const PLOT_WIDTH: u32 = 960;
pub const PLOT_HEIGHT: u32 = 640;

/// DejaVu Sans 2.37 from Debian's fonts-dejavu-core; licence in assets/fonts/DejaVu-LICENSE.
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

impl Column {
    /// `name (unit)`, or just `name` when the unit is empty.
    pub fn heading(&self) -> String {
        if self.unit.trim().is_empty() {
            self.name.clone()
        } else {
            format!("{} ({})", self.name, self.unit)
        }
    }
}

/// Writes DIR/STEM.md, .csv, .json, .svg and .png, creating DIR if it is missing, and returns
/// the paths written in that order. `machine` is the line naming what the study ran on (see
/// `study::machine_description`). A table whose rows do not match its columns, a plot column
/// out of range, a bad stem or a folder that cannot be created is `Error::Usage` (exit 2).
pub fn write_all(dir: &Path, stem: &str, table: &Table, plot: &PlotSpec, machine: &str) -> Result<Vec<PathBuf>> {
    validate(stem, table, plot)?;
    let json = serde_json::to_string_pretty(&to_json(table, machine))
        .map_err(|e| Error::Unsupported(format!("cannot write the study's JSON: {e}")))?;
    let files: [(&str, Vec<u8>); 5] = [
        ("md", to_markdown(table, machine).into_bytes()),
        ("csv", to_csv(table).into_bytes()),
        ("json", (json + "\n").into_bytes()),
        ("svg", plot_svg(table, plot)?.into_bytes()),
        ("png", plot_png(table, plot)?),
    ];
    ensure_folder(dir)?;
    let mut written = Vec::with_capacity(files.len());
    for (extension, bytes) in files {
        let path = dir.join(format!("{stem}.{extension}"));
        write_atomically(&path, &bytes)?;
        written.push(path);
    }
    Ok(written)
}

/// Creates the output folder `dir` (and its parents) if it is missing. A path that is a file,
/// or one that cannot be created, is `Error::Usage`. `write_all` calls it; a study command can
/// call it first too, so that a bad `-o` fails before anything is measured.
pub fn ensure_folder(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        return Err(Error::Usage(format!("{} is not a folder", dir.display())));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::Usage(format!("{}: cannot create the output folder: {e}", dir.display())))
}

fn validate(stem: &str, table: &Table, plot: &PlotSpec) -> Result<()> {
    if stem.is_empty() || stem.contains(['/', '\\']) || stem == "." || stem == ".." {
        return Err(Error::Usage(format!("{stem:?} is not a file name stem")));
    }
    let n = table.columns.len();
    for (what, index) in [("x", plot.x_column), ("y", plot.y_column)] {
        if index >= n {
            return Err(Error::Usage(format!("the plot's {what} column is {index}, but the table has {n} columns")));
        }
    }
    for (i, column) in table.columns.iter().enumerate() {
        if table.columns[..i].iter().any(|c| c.name == column.name) {
            return Err(Error::Usage(format!("the table has two columns named {:?}", column.name)));
        }
    }
    for row in &table.rows {
        if row.values.len() != n {
            return Err(Error::Usage(format!("row {:?} has {} values for {n} columns", row.label, row.values.len())));
        }
    }
    Ok(())
}

/// A number to three significant digits for people: `0.00123`, `0.500`, `12.3`, `1230`,
/// `1.23e-5`, `4.56e7`; `inf`, `-inf` and `NaN` as such, zero as `0`.
pub fn format_number(v: f64) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.into();
    }
    if v == 0.0 {
        return "0".into();
    }
    // `{:.2e}` rounds to three significant digits and says which decade the result is in.
    let scientific = format!("{v:.2e}");
    let exponent: i32 = scientific.split_once('e').and_then(|(_, e)| e.parse().ok()).unwrap_or(0);
    if !(-3..6).contains(&exponent) {
        return scientific;
    }
    let rounded: f64 = scientific.parse().unwrap_or(v);
    format!("{rounded:.*}", (2 - exponent).max(0) as usize)
}

/// A number for machines: the shortest text that parses back to the same f64 (`inf`, `-inf`
/// and `NaN` for the non-finite), in exponent form only when it is very large or small.
fn plain_number(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-5..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The table in Markdown: a heading, the machine line, then the table with numbers to three
/// significant digits.
pub fn to_markdown(table: &Table, machine: &str) -> String {
    let cell = |text: &str| text.replace('|', "\\|").replace('\n', " ");
    let mut md = format!("# {}\n\nMachine: {}\n\n", cell(&table.title), cell(machine));
    md += "| |";
    for column in &table.columns {
        md += &format!(" {} |", cell(&column.heading()));
    }
    md += "\n| --- |";
    md += &" ---: |".repeat(table.columns.len());
    md += "\n";
    for row in &table.rows {
        md += &format!("| {} |", cell(&row.label));
        for v in &row.values {
            md += &format!(" {} |", format_number(*v));
        }
        md += "\n";
    }
    md
}

/// One CSV field, quoted (RFC 4180) when it holds a comma, quote or line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The table as CSV: a header `label,NAME (UNIT),...` and one line per row with the full
/// precision of each value.
pub fn to_csv(table: &Table) -> String {
    let mut csv = String::from("label");
    for column in &table.columns {
        csv += ",";
        csv += &csv_field(&column.heading());
    }
    csv += "\n";
    for row in &table.rows {
        csv += &csv_field(&row.label);
        for v in &row.values {
            csv += ",";
            csv += &plain_number(*v);
        }
        csv += "\n";
    }
    csv
}

/// The table as JSON: `{"title", "machine", "columns": [{"name", "unit"}], "rows": [{"label",
/// "values": {NAME: VALUE}}]}`, with non-finite values as `null`.
pub fn to_json(table: &Table, machine: &str) -> serde_json::Value {
    use serde_json::{json, Map, Number, Value};
    let columns: Vec<Value> = table.columns.iter().map(|c| json!({ "name": c.name, "unit": c.unit })).collect();
    let rows: Vec<Value> = table
        .rows
        .iter()
        .map(|row| {
            let values: Map<String, Value> = table
                .columns
                .iter()
                .zip(&row.values)
                .map(|(c, v)| (c.name.clone(), Number::from_f64(*v).map_or(Value::Null, Value::Number)))
                .collect();
            json!({ "label": row.label, "values": values })
        })
        .collect();
    json!({ "title": table.title, "machine": machine, "columns": columns, "rows": rows })
}

/// The plot as an SVG document.
pub fn plot_svg(table: &Table, plot: &PlotSpec) -> Result<String> {
    validate("svg", table, plot)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (PLOT_WIDTH, PLOT_HEIGHT)).into_drawing_area();
        draw_plot(&root, table, plot)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// The plot as a PNG image of PLOT_WIDTH x PLOT_HEIGHT pixels.
pub fn plot_png(table: &Table, plot: &PlotSpec) -> Result<Vec<u8>> {
    validate("png", table, plot)?;
    let mut rgb = vec![0u8; PLOT_WIDTH as usize * PLOT_HEIGHT as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (PLOT_WIDTH, PLOT_HEIGHT)).into_drawing_area();
        draw_plot(&root, table, plot)?;
        root.present().map_err(plot_error)?;
    }
    rgb_png(PLOT_WIDTH, PLOT_HEIGHT, rgb)
}

/// A drawn plot's RGB8 pixels as a PNG.
pub(super) fn rgb_png(width: u32, height: u32, rgb: Vec<u8>) -> Result<Vec<u8>> {
    let mut png = Vec::new();
    image::RgbImage::from_raw(width, height, rgb)
        .ok_or_else(|| Error::Unsupported("plot buffer does not match its size".into()))?
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| Error::Unsupported(format!("encoding the plot failed: {e}")))?;
    Ok(png)
}

pub(super) fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::Unsupported(format!("drawing the plot failed: {e}"))
}

/// Registers the embedded font as plotters' `sans-serif` family, once per process.
pub(super) fn register_font() -> Result<()> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(Error::Unsupported("the embedded plot font (DejaVu Sans) could not be loaded".into()))
    }
}

/// A point to plot: where, its label, whether the label goes to its left (points near the
/// right edge, so the label stays inside the plot), and how far down it is moved (pixels) so
/// that labels of points close together do not print over each other.
struct Point<'a> {
    x: f64,
    y: f64,
    label: &'a str,
    label_left: bool,
    label_dy: i32,
}

/// Line height of the point labels, in pixels.
const LABEL_LINE: i32 = 17;

/// Each label's downward shift: one line per earlier point whose label would overlap it
/// (within about a label's width and height, as fractions of the plot).
fn label_shifts(fractions: &[(f64, f64)]) -> Vec<i32> {
    (0..fractions.len())
        .map(|i| {
            let (x, y) = fractions[i];
            let near = fractions[..i].iter().filter(|(px, py)| (x - px).abs() < 0.12 && (y - py).abs() < 0.04);
            near.count() as i32 * LABEL_LINE
        })
        .collect()
}

/// The largest magnitude plotted (and, on a log axis, the smallest): beyond it plotters'
/// pixel arithmetic overflows, so such rows are left out like the non-finite ones.
const PLOT_LIMIT: f64 = 1e300;

/// Whether `v` can be placed on a linear or log axis.
pub(super) fn plottable(v: f64, log: bool) -> bool {
    v.is_finite() && v.abs() <= PLOT_LIMIT && (!log || v >= 1.0 / PLOT_LIMIT)
}

/// The axis range that shows `values` (all `plottable`) with a margin: linear, or in decades
/// for a log axis. Degenerate sets (none, or all equal) get a range around them.
pub(super) fn axis_range(values: &[f64], log: bool) -> (f64, f64) {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if values.is_empty() {
        return if log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let decades = hi.log10() - lo.log10();
        let margin = if decades > 1e-9 { 10f64.powf(0.06 * decades) } else { 2.0 };
        (lo / margin, hi * margin)
    } else {
        let span = hi - lo;
        let margin = if span > 1e-12 * lo.abs().max(hi.abs()) {
            0.06 * span
        } else if lo != 0.0 {
            0.1 * lo.abs()
        } else {
            1.0
        };
        (lo - margin, hi + margin)
    }
}

/// Tick values for a log axis from `lo` to `hi` (0 < lo < hi): 1, 2 and 5 times the powers of
/// ten, or all nine per decade for a short range, or every k-th power of ten for a long one,
/// so there are about 3 to 10; for a range too short for any of those, four evenly spaced (in
/// log terms) values.
pub(super) fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    const MAX_TICKS: usize = 10;
    let ticks = |mantissas: &[f64], decade_step: i32| -> Vec<f64> {
        let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        let mut out = Vec::new();
        let mut e = first - first.rem_euclid(decade_step);
        while e <= last {
            for m in mantissas {
                // Parsed, so that 3e-2 is the same f64 as the literal 0.03.
                let v: f64 = format!("{m}e{e}").parse().unwrap_or(f64::NAN);
                if v >= lo && v <= hi {
                    out.push(v);
                }
            }
            e += decade_step;
        }
        out
    };
    let all = ticks(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], 1);
    if all.len() < 3 {
        let ratio = hi / lo;
        return (1..=4).map(|i| lo * ratio.powf(i as f64 / 5.0)).collect();
    }
    if all.len() <= MAX_TICKS {
        return all;
    }
    let some = ticks(&[1.0, 2.0, 5.0], 1);
    if some.len() <= MAX_TICKS {
        return some;
    }
    (1..).map(|step| ticks(&[1.0], step)).find(|t| t.len() <= MAX_TICKS).unwrap_or_default()
}

/// An axis tick label: three significant digits without trailing zeros (`0.08`, `1.5e6`).
pub(super) fn tick_label(v: f64) -> String {
    let text = format_number(v);
    let (mantissa, exponent) = match text.split_once('e') {
        Some((m, e)) => (m.to_string(), format!("e{e}")),
        None => (text.clone(), String::new()),
    };
    if !mantissa.contains('.') {
        return text;
    }
    format!("{}{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
}

/// Where `v` falls between `lo` and `hi`, 0 to 1, on a linear or log axis.
fn fraction(v: f64, (lo, hi): (f64, f64), log: bool) -> f64 {
    if log {
        (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
    } else {
        (v - lo) / (hi - lo)
    }
}

fn draw_plot<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, table: &Table, plot: &PlotSpec) -> Result<()> {
    register_font()?;
    let kept: Vec<&Row> = table
        .rows
        .iter()
        .filter(|r| plottable(r.values[plot.x_column], plot.log_x) && plottable(r.values[plot.y_column], plot.log_y))
        .collect();
    let xs: Vec<f64> = kept.iter().map(|r| r.values[plot.x_column]).collect();
    let ys: Vec<f64> = kept.iter().map(|r| r.values[plot.y_column]).collect();
    let x_range = axis_range(&xs, plot.log_x);
    let y_range = axis_range(&ys, plot.log_y);
    let fractions: Vec<(f64, f64)> = xs
        .iter()
        .zip(&ys)
        .map(|(&x, &y)| (fraction(x, x_range, plot.log_x), fraction(y, y_range, plot.log_y)))
        .collect();
    let points: Vec<Point> = kept
        .iter()
        .zip(fractions.iter().zip(label_shifts(&fractions)))
        .map(|(r, (&(fx, _), label_dy))| {
            let (x, y) = (r.values[plot.x_column], r.values[plot.y_column]);
            Point { x, y, label: &r.label, label_left: fx > 0.7, label_dy }
        })
        .collect();
    let chart = Chart {
        title: &plot.title,
        x_desc: table.columns[plot.x_column].heading(),
        y_desc: table.columns[plot.y_column].heading(),
        points: &points,
    };
    root.fill(&WHITE).map_err(plot_error)?;
    let (x, y) = (x_range.0..x_range.1, y_range.0..y_range.1);
    // plotters puts log ticks only on powers of ten (none at all inside one decade): choose them.
    let log = |(lo, hi): (f64, f64)| (lo..hi).log_scale().with_key_points(log_ticks(lo, hi));
    match (plot.log_x, plot.log_y) {
        (false, false) => chart.draw(root, x, y),
        (true, false) => chart.draw(root, log(x_range), y),
        (false, true) => chart.draw(root, x, log(y_range)),
        (true, true) => chart.draw(root, log(x_range), log(y_range)),
    }
}

struct Chart<'a> {
    title: &'a str,
    x_desc: String,
    y_desc: String,
    points: &'a [Point<'a>],
}

impl Chart<'_> {
    fn draw<DB, X, Y>(&self, root: &DrawingArea<DB, Shift>, x: X, y: Y) -> Result<()>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(root)
            .caption(self.title, ("sans-serif", 26))
            .margin(24)
            .x_label_area_size(56)
            .y_label_area_size(84)
            .build_cartesian_2d(x, y)
            .map_err(plot_error)?;
        let number = |v: &f64| tick_label(*v);
        chart
            .configure_mesh()
            .x_desc(self.x_desc.as_str())
            .y_desc(self.y_desc.as_str())
            .axis_desc_style(("sans-serif", 18))
            .label_style(("sans-serif", 14))
            .x_label_formatter(&number)
            .y_label_formatter(&number)
            .draw()
            .map_err(plot_error)?;
        let colour = RGBColor(31, 119, 180);
        chart
            .draw_series(self.points.iter().map(|p| {
                let (anchor, dx) = if p.label_left { (HPos::Right, -8) } else { (HPos::Left, 8) };
                let style = TextStyle::from(("sans-serif", 15).into_font()).pos(Pos::new(anchor, VPos::Center));
                EmptyElement::at((p.x, p.y))
                    + Circle::new((0, 0), 5, colour.filled())
                    + Text::new(p.label.to_string(), (dx, p.label_dy), style)
            }))
            .map_err(plot_error)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_of_points_close_together_are_stacked() {
        // Three points nearly on top of each other and one far away.
        let shifts = label_shifts(&[(0.9, 0.2), (0.91, 0.2), (0.92, 0.21), (0.1, 0.9)]);
        assert_eq!(shifts, [0, LABEL_LINE, 2 * LABEL_LINE, 0]);
    }

    fn column(name: &str, unit: &str) -> Column {
        Column { name: name.into(), unit: unit.into() }
    }

    fn row(label: &str, values: &[f64]) -> Row {
        Row { label: label.into(), values: values.to_vec() }
    }

    fn table() -> Table {
        Table {
            title: "Texture filtering: error against time".into(),
            columns: vec![column("GPU time", "ms"), column("mean FLIP", ""), column("PSNR", "dB")],
            rows: vec![
                row("nearest", &[0.412, 0.0831, 21.5]),
                row("bilinear", &[0.47, 0.0512, 25.26]),
                row("trilinear", &[0.5, 0.031_25, 28.0]),
                row("aniso16", &[1.937_5, 0.0123, f64::INFINITY]),
            ],
        }
    }

    fn spec(log_x: bool, log_y: bool) -> PlotSpec {
        PlotSpec { x_column: 0, y_column: 1, log_x, log_y, title: "Error against GPU time".into() }
    }

    /// A fresh, empty scratch folder (removed by the caller).
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("blinn-study-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn writes_every_file_and_they_read_back() {
        let dir = scratch("all");
        let nested = dir.join("missing/folder");
        let table = table();
        let machine = "llvmpipe (LLVM 15.0.6, 256 bits), Mesa 22.3.6 (LLVM 15.0.6); CPU: test, 2 cores";
        let written = write_all(&nested, "filtering", &table, &spec(true, true), machine).unwrap();
        let names: Vec<String> =
            written.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
        assert_eq!(names, ["filtering.md", "filtering.csv", "filtering.json", "filtering.svg", "filtering.png"]);
        for path in &written {
            assert!(path.is_file(), "{} missing", path.display());
        }

        let md = std::fs::read_to_string(&written[0]).unwrap();
        assert!(md.starts_with(&format!("# {}\n\nMachine: {machine}\n", table.title)), "{md}");
        assert!(md.contains("| | GPU time (ms) | mean FLIP | PSNR (dB) |"), "{md}");
        assert!(md.contains("| aniso16 | 1.94 | 0.0123 | inf |"), "{md}");
        assert!(md.contains("| bilinear | 0.470 | 0.0512 | 25.3 |"), "{md}");

        let csv = std::fs::read_to_string(&written[1]).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("label,GPU time (ms),mean FLIP,PSNR (dB)"));
        for (line, expected) in lines.by_ref().zip(&table.rows) {
            let mut fields = line.split(',');
            assert_eq!(fields.next(), Some(expected.label.as_str()));
            let values: Vec<f64> = fields.map(|f| f.parse().unwrap()).collect();
            assert_eq!(values, expected.values, "{line}");
        }
        assert_eq!(csv.lines().count(), table.rows.len() + 1);

        let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&written[2]).unwrap()).unwrap();
        assert_eq!(json["title"], table.title.as_str());
        assert_eq!(json["machine"], machine);
        assert_eq!(json["columns"][0], serde_json::json!({ "name": "GPU time", "unit": "ms" }));
        assert_eq!(json["rows"].as_array().unwrap().len(), 4);
        assert_eq!(json["rows"][1]["label"], "bilinear");
        assert_eq!(json["rows"][1]["values"]["mean FLIP"], 0.0512);
        assert!(json["rows"][3]["values"]["PSNR"].is_null());

        let svg = std::fs::read_to_string(&written[3]).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(200)]);
        for r in &table.rows {
            assert!(svg.contains(&r.label), "label {} missing from the SVG", r.label);
        }
        for text in ["Error against GPU time", "GPU time (ms)", "mean FLIP"] {
            assert!(svg.contains(text), "{text} missing from the SVG");
        }

        let png = image::open(&written[4]).unwrap().into_rgb8();
        assert_eq!(png.dimensions(), (PLOT_WIDTH, PLOT_HEIGHT));
        // Text and axes were drawn: a fair number of dark pixels on the white background.
        let dark = png.pixels().filter(|p| p.0.iter().all(|&c| c < 100)).count();
        assert!(dark > 2000, "only {dark} dark pixels");

        // Writing again replaces the files in place.
        write_all(&nested, "filtering", &table, &spec(false, false), machine).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn non_finite_and_non_positive_values_are_left_out_of_plots() {
        let mut table = table();
        table.rows.push(row("nan-time", &[f64::NAN, 0.02, 1.0]));
        table.rows.push(row("zero-error", &[0.6, 0.0, 1.0]));
        table.rows.push(row("negative-time", &[-1.0, 0.02, 1.0]));
        table.rows.push(row("infinite-error", &[0.7, f64::INFINITY, 1.0]));
        for (log_x, log_y) in [(false, false), (true, false), (false, true), (true, true)] {
            let svg = plot_svg(&table, &spec(log_x, log_y)).unwrap();
            assert!(svg.contains("trilinear"));
            assert!(!svg.contains("nan-time") && !svg.contains("infinite-error"));
            assert_eq!(svg.contains("zero-error"), !log_y, "log_y {log_y}");
            assert_eq!(svg.contains("negative-time"), !log_x, "log_x {log_x}");
            plot_png(&table, &spec(log_x, log_y)).unwrap();
        }
    }

    #[test]
    fn degenerate_tables_still_plot() {
        let empty = Table { title: "empty".into(), columns: vec![column("a", ""), column("b", "")], rows: vec![] };
        let one = Table { rows: vec![row("only", &[3.0, 3.0])], ..empty.clone() };
        let same = Table { rows: vec![row("p", &[0.0, 0.0]), row("q", &[0.0, 0.0])], ..empty.clone() };
        let none = Table { rows: vec![row("nan", &[f64::NAN, f64::NEG_INFINITY])], ..empty.clone() };
        let huge = Table {
            rows: vec![
                row("max", &[f64::MAX, -f64::MAX]),
                row("big", &[1e300, -1e300]),
                row("small", &[-1e300, 5e-324]),
            ],
            ..empty.clone()
        };
        let tiny = Table { rows: vec![row("t1", &[1e-300, 1e-300]), row("t2", &[2e-300, 3e-300])], ..empty.clone() };
        let close =
            Table { rows: vec![row("c1", &[1.0, 1.0]), row("c2", &[1.0 + 1e-15, 1.0 + 2e-16])], ..empty.clone() };
        for t in [&empty, &one, &same, &none, &huge, &tiny, &close] {
            for (log_x, log_y) in [(false, false), (true, true)] {
                let plot = PlotSpec { x_column: 0, y_column: 1, log_x, log_y, title: t.title.clone() };
                plot_svg(t, &plot).unwrap();
                plot_png(t, &plot).unwrap();
            }
        }
    }

    #[test]
    fn bad_specs_and_folders_are_usage_errors() {
        let table = table();
        let dir = scratch("bad");
        let usage = |result: Result<Vec<PathBuf>>| match result {
            Err(e @ Error::Usage(_)) => assert_eq!(e.exit_code(), 2),
            other => panic!("expected a usage error, got {other:?}"),
        };
        usage(write_all(&dir, "s", &table, &PlotSpec { x_column: 3, ..spec(false, false) }, "m"));
        usage(write_all(&dir, "s", &table, &PlotSpec { y_column: 9, ..spec(false, false) }, "m"));
        usage(write_all(&dir, "a/b", &table, &spec(false, false), "m"));
        usage(write_all(&dir, "", &table, &spec(false, false), "m"));
        let mut ragged = table.clone();
        ragged.rows[1].values.pop();
        usage(write_all(&dir, "s", &ragged, &spec(false, false), "m"));
        let mut twins = table.clone();
        twins.columns[1].name = "GPU time".into();
        usage(write_all(&dir, "s", &twins, &spec(false, false), "m"));
        assert!(!dir.exists(), "nothing is written for a bad table");
        // A file where the folder should be.
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("plain-file");
        std::fs::write(&file, b"x").unwrap();
        usage(write_all(&file, "s", &table, &spec(false, false), "m"));
        usage(write_all(&file.join("below"), "s", &table, &spec(false, false), "m"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn numbers_for_people_have_three_significant_digits() {
        let cases = [
            (0.0, "0"),
            (1.0, "1.00"),
            (0.5, "0.500"),
            (12.345, "12.3"),
            (999.6, "1000"),
            (1234.5, "1230"),
            (123_456.0, "123000"),
            (1.5e6, "1.50e6"),
            (0.001_234_5, "0.00123"),
            (0.000_123_45, "1.23e-4"),
            (-0.0512, "-0.0512"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::NAN, "NaN"),
        ];
        for (v, text) in cases {
            assert_eq!(format_number(v), text, "{v}");
        }
    }

    #[test]
    fn log_ticks_are_round_numbers_in_range() {
        assert_eq!(log_ticks(0.01, 0.1), [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09, 0.1]);
        let ticks = log_ticks(0.3, 2.0);
        assert_eq!(
            ticks.iter().map(|v| tick_label(*v)).collect::<Vec<_>>(),
            ["0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1", "2"]
        );
        assert_eq!(
            log_ticks(0.5, 200.0).iter().map(|v| tick_label(*v)).collect::<Vec<_>>(),
            ["0.5", "1", "2", "5", "10", "20", "50", "100", "200"]
        );
        let decades = log_ticks(1e-30, 1e30);
        assert!((3..=10).contains(&decades.len()), "{decades:?}");
        assert!(decades.windows(2).all(|w| (w[1] / w[0] - 1e7).abs() < 1e-3), "{decades:?}");
        let narrow = log_ticks(1.01, 1.05);
        assert_eq!(narrow.len(), 4);
        assert!(narrow.iter().all(|v| (1.01..=1.05).contains(v)));
        for (lo, hi) in [(1e-300, 1e300), (f64::MIN_POSITIVE, 3.0), (2.0, 2.000001)] {
            let ticks = log_ticks(lo, hi);
            assert!((2..=10).contains(&ticks.len()), "{lo}..{hi}: {ticks:?}");
        }
        assert_eq!(tick_label(0.08), "0.08");
        assert_eq!(tick_label(1.5e6), "1.5e6");
        assert_eq!(tick_label(1200.0), "1200");
        assert_eq!(tick_label(0.0), "0");
    }

    #[test]
    fn numbers_for_machines_round_trip() {
        for v in [0.0, 0.1, 1.0 / 3.0, 1e-7, 6.02e23, -2.5, f64::MAX, f64::MIN_POSITIVE, f64::INFINITY] {
            assert_eq!(plain_number(v).parse::<f64>().unwrap(), v, "{}", plain_number(v));
        }
        assert!(plain_number(f64::NAN).parse::<f64>().unwrap().is_nan());
        assert_eq!(plain_number(0.25), "0.25");
        assert_eq!(csv_field("a, \"b\""), "\"a, \"\"b\"\"\"");
    }
}
