//! The one picture `blinn study all` draws over every study: each configuration's error
//! against its time, one colour per study, with each study's Pareto front (the points that no
//! other point of the same study beats in both time and error) joined by a line.
//!
//! The studies measure error in different units (FLIP, RMSE, misclassified pixels, angles,
//! 8-bit steps), so no error can be compared across them. Each study's error is divided by
//! its own best (smallest positive) error: every study's best point sits at 1, and the height
//! of a point says how many times worse than that study's best it is, which reads the same in
//! every unit. Both axes are logarithmic. Time is the study's own plot's x column: the
//! frame's GPU time in most, a pass's or a chain's build in some (see docs/studies.md).

use super::report::{axis_range, log_ticks, plot_error, plottable, register_font, tick_label, PlotSpec, Table};
use crate::error::Result;
use crate::output::write_atomically;
use plotters::coord::combinators::{BindKeyPoints, IntoLogRange};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// One study's part of the picture: its name (the legend's), its table and the plot spec
/// whose x (time) and y (error) columns are used.
pub struct StudyPoints<'a> {
    pub name: &'a str,
    pub table: &'a Table,
    pub plot: &'a PlotSpec,
}

/// A point of the picture: the row's label, its time, its error in the study's unit, that
/// error over the study's best, and whether it is on the study's Pareto front.
#[derive(Clone, Debug, PartialEq)]
pub struct ParetoPoint {
    pub label: String,
    pub time: f64,
    pub error: f64,
    pub relative: f64,
    pub front: bool,
}

/// Which of `points` (time, error) are on the Pareto front: no other point is at most as slow
/// and at most as wrong, and strictly better in one of the two. Equal points are all on it.
pub fn front(points: &[(f64, f64)]) -> Vec<bool> {
    points.iter().map(|&(x, y)| !points.iter().any(|&(ox, oy)| ox <= x && oy <= y && (ox < x || oy < y))).collect()
}

/// A study's plottable points (time and error both positive and finite), each error divided by
/// the smallest of them, with the front marked.
pub fn normalised(study: &StudyPoints) -> Vec<ParetoPoint> {
    let (xc, yc) = (study.plot.x_column, study.plot.y_column);
    let kept: Vec<(&str, f64, f64)> = study
        .table
        .rows
        .iter()
        .filter_map(|r| {
            let (x, y) = (*r.values.get(xc)?, *r.values.get(yc)?);
            (plottable(x, true) && plottable(y, true)).then_some((r.label.as_str(), x, y))
        })
        .collect();
    let best = kept.iter().map(|p| p.2).fold(f64::INFINITY, f64::min);
    let on_front = front(&kept.iter().map(|p| (p.1, p.2)).collect::<Vec<_>>());
    kept.iter()
        .zip(on_front)
        .map(|(&(label, time, error), front)| ParetoPoint {
            label: label.to_string(),
            time,
            error,
            relative: error / best,
            front,
        })
        .collect()
}

/// Distinct colours (matplotlib's tab10 and six more), one per study, in order: `all` has 14
/// studies with an error, and a colour used twice would merge two studies' points.
const PALETTE: [RGBColor; 16] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 128),
    RGBColor(128, 128, 0),
    RGBColor(0, 128, 128),
    RGBColor(128, 0, 64),
    RGBColor(255, 200, 0),
    RGBColor(100, 100, 255),
];

pub const WIDTH: u32 = 1280;
pub const HEIGHT: u32 = 860;

const TITLE: &str = "Every knob: error (over each study's best) against time; lines join each study's Pareto front";

/// Writes DIR/pareto.svg, .png and .csv (every point: study, row, time, error, relative
/// error, on the front) and returns their paths.
pub fn write(dir: &Path, studies: &[StudyPoints]) -> Result<Vec<PathBuf>> {
    let points: Vec<(&str, Vec<ParetoPoint>)> = studies.iter().map(|s| (s.name, normalised(s))).collect();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        draw(&root, &points)?;
        root.present().map_err(plot_error)?;
    }
    let mut rgb = vec![0u8; WIDTH as usize * HEIGHT as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
        draw(&root, &points)?;
        root.present().map_err(plot_error)?;
    }
    let png = super::report::rgb_png(WIDTH, HEIGHT, rgb)?;
    let mut csv = String::from("study,label,time (ms),error,relative error,front\n");
    for (study, pts) in &points {
        for p in pts {
            let label = p.label.replace('"', "\"\"");
            csv += &format!("{study},\"{label}\",{},{},{},{}\n", p.time, p.error, p.relative, u8::from(p.front));
        }
    }
    let mut written = Vec::new();
    for (extension, bytes) in [("svg", svg.into_bytes()), ("png", png), ("csv", csv.into_bytes())] {
        let path = dir.join(format!("pareto.{extension}"));
        write_atomically(&path, &bytes)?;
        written.push(path);
    }
    Ok(written)
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, studies: &[(&str, Vec<ParetoPoint>)]) -> Result<()> {
    register_font()?;
    root.fill(&WHITE).map_err(plot_error)?;
    let all = || studies.iter().flat_map(|(_, p)| p.iter());
    let x_range = axis_range(&all().map(|p| p.time).collect::<Vec<_>>(), true);
    let y_range = axis_range(&all().map(|p| p.relative).collect::<Vec<_>>(), true);
    let log = |(lo, hi): (f64, f64)| (lo..hi).log_scale().with_key_points(log_ticks(lo, hi));
    let mut chart = ChartBuilder::on(root)
        .caption(TITLE, ("sans-serif", 24))
        .margin(24)
        .x_label_area_size(56)
        .y_label_area_size(84)
        .build_cartesian_2d(log(x_range), log(y_range))
        .map_err(plot_error)?;
    let number = |v: &f64| tick_label(*v);
    chart
        .configure_mesh()
        .x_desc("time (ms): GPU time per frame, or the study's own cost column")
        .y_desc("error / the study's smallest error")
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 14))
        .x_label_formatter(&number)
        .y_label_formatter(&number)
        .draw()
        .map_err(plot_error)?;
    for (i, (name, points)) in studies.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let mut line: Vec<(f64, f64)> = points.iter().filter(|p| p.front).map(|p| (p.time, p.relative)).collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(std::iter::once(PathElement::new(line, colour.stroke_width(2)))).map_err(plot_error)?;
        // Front points filled, the others hollow: the legend's marker is a filled one.
        chart
            .draw_series(points.iter().map(|p| {
                let style = if p.front { colour.filled() } else { colour.stroke_width(1) };
                Circle::new((p.time, p.relative), if p.front { 5 } else { 4 }, style)
            }))
            .map_err(plot_error)?
            .label(format!("{name} ({} points)", points.len()))
            .legend(move |(x, y)| Circle::new((x, y), 5, colour.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(plot_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::report::{Column, Row};

    #[test]
    fn the_front_keeps_exactly_the_undominated_points() {
        // (time, error): b is beaten by a (as fast, more wrong), d by c in both; e is the
        // slowest but the most accurate; f equals a.
        let points = [(1.0, 0.5), (1.0, 0.6), (2.0, 0.3), (3.0, 0.4), (5.0, 0.1), (1.0, 0.5)];
        assert_eq!(front(&points), [true, false, true, false, true, true]);
        assert_eq!(front(&[]), Vec::<bool>::new());
        assert_eq!(front(&[(4.0, 2.0)]), [true]);
    }

    fn study_table() -> Table {
        let row = |label: &str, values: &[f64]| Row { label: label.into(), values: values.to_vec() };
        Table {
            title: "t".into(),
            columns: vec![
                Column { name: "GPU time".into(), unit: "ms".into() },
                Column { name: "error".into(), unit: String::new() },
            ],
            rows: vec![
                row("fast", &[1.0, 0.4]),
                row("slow", &[8.0, 0.1]),
                row("wasteful", &[9.0, 0.2]),
                row("no time", &[f64::NAN, 0.05]),
                row("exact", &[2.0, 0.0]),
            ],
        }
    }

    #[test]
    fn errors_are_over_the_study_best_and_unplottable_rows_are_left_out() {
        let table = study_table();
        let plot = PlotSpec { x_column: 0, y_column: 1, log_x: true, log_y: true, title: "t".into() };
        let points = normalised(&StudyPoints { name: "s", table: &table, plot: &plot });
        // NaN time and zero error cannot go on log axes; the best plottable error is 0.1.
        let labels: Vec<&str> = points.iter().map(|p| p.label.as_str()).collect();
        assert_eq!(labels, ["fast", "slow", "wasteful"]);
        let relative: Vec<f64> = points.iter().map(|p| p.relative).collect();
        for (got, want) in relative.iter().zip([4.0, 1.0, 2.0]) {
            assert!((got - want).abs() < 1e-12, "{relative:?}");
        }
        assert_eq!(points.iter().map(|p| p.front).collect::<Vec<_>>(), [true, true, false]);
    }

    #[test]
    fn the_picture_and_its_points_are_written() {
        let table = study_table();
        let plot = PlotSpec { x_column: 0, y_column: 1, log_x: true, log_y: true, title: "t".into() };
        let dir = std::env::temp_dir().join(format!("blinn-pareto-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let studies = [
            StudyPoints { name: "first", table: &table, plot: &plot },
            StudyPoints { name: "second", table: &table, plot: &plot },
        ];
        let written = write(&dir, &studies).unwrap();
        let svg = std::fs::read_to_string(&written[0]).unwrap();
        assert!(svg.contains("first (3 points)") && svg.contains("second (3 points)"), "legend missing");
        let png = image::open(&written[1]).unwrap().into_rgb8();
        assert_eq!(png.dimensions(), (WIDTH, HEIGHT));
        // Both studies' colours are drawn.
        for colour in &PALETTE[..2] {
            assert!(png.pixels().any(|p| p.0 == [colour.0, colour.1, colour.2]), "{colour:?} missing");
        }
        let csv = std::fs::read_to_string(&written[2]).unwrap();
        assert_eq!(csv.lines().count(), 1 + 2 * 3);
        assert!(csv.contains("first,\"wasteful\",9,0.2,2,0"), "{csv}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
