//! The report's figures as SVG, one per figure of the paper's evaluation (Figs. 6–9).

use std::path::Path;

use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;

use super::stats::{kde, mean_ci99, mean_gap_curve, quantile, GapTrace};

/// Figure size in pixels.
const SIZE: (u32, u32) = (800, 520);
/// Title font.
const TITLE: (&str, u32) = ("sans-serif", 22);

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Ten distinct colours (matplotlib's tab10): a run has up to nine model variants.
fn colour(i: usize) -> RGBColor {
    const COLOURS: [RGBColor; 10] = [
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
    ];
    COLOURS[i % COLOURS.len()]
}

/// One named series of values (a model variant).
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// The values.
    pub values: Vec<f64>,
}

/// The category axis of `n` series. Plotters' segmented range `a..b` has a segment for
/// every value of `a..=b`, so the range ends at `n − 1`.
fn category_range(
    n: usize,
) -> plotters::coord::ranged1d::SegmentedCoord<plotters::coord::types::RangedCoordusize> {
    (0..n.max(2) - 1).into_segmented()
}

/// The legend sample of a series drawn as a line of colour `c`.
fn legend_line(x: i32, y: i32, c: RGBColor) -> PathElement<(i32, i32)> {
    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
}

/// Draws the legend of a chart with labelled series, boxed in the top right.
fn draw_legend<
    'a,
    'b: 'a,
    X: plotters::coord::ranged1d::Ranged,
    Y: plotters::coord::ranged1d::Ranged,
>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>,
) -> DrawResult {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

fn upper(max: f64) -> f64 {
    if max.is_finite() && max > 0.0 {
        max * 1.1
    } else {
        1.0
    }
}

/// The coordinates of a chart with one category per series along x and values along y.
type CategoryCoords = Cartesian2d<
    plotters::coord::ranged1d::SegmentedCoord<plotters::coord::types::RangedCoordusize>,
    plotters::coord::types::RangedCoordf64,
>;

/// A chart over [`CategoryCoords`] drawn into an SVG.
type CategoryChart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, CategoryCoords>;

/// A chart with one category per series along x (labelled with the series' labels) and
/// values from 0 to a little above `max` along y.
fn category_chart<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    title: &str,
    y_desc: &str,
    series: &[Series<'_>],
    max: f64,
) -> Result<CategoryChart<'a, 'b>, Box<dyn std::error::Error>> {
    let mut chart = ChartBuilder::on(root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(category_range(series.len()), 0.0..upper(max))?;
    let labels: Vec<String> = series.iter().map(|s| s.label.to_string()).collect();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("model")
        .y_desc(y_desc)
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => labels.get(*i).cloned().unwrap_or_default(),
            _ => String::new(),
        })
        .draw()?;
    Ok(chart)
}

/// Boxplot of a value per series (Fig. 6/7, panel 1): the box spans the quartiles, the line
/// is the median, the whiskers reach the most extreme values within 1.5 IQR of the box, and
/// the points beyond are drawn one by one.
pub fn boxplot(path: &Path, title: &str, y_desc: &str, series: &[Series<'_>]) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let max = series
        .iter()
        .flat_map(|s| s.values.iter().copied())
        .fold(0.0, f64::max);
    let mut chart = category_chart(&root, title, y_desc, series, max)?;
    for (i, s) in series.iter().enumerate() {
        let (Some(q1), Some(med), Some(q3)) = (
            quantile(&s.values, 0.25),
            quantile(&s.values, 0.5),
            quantile(&s.values, 0.75),
        ) else {
            continue;
        };
        let iqr = q3 - q1;
        let inside = |v: &f64| *v >= q1 - 1.5 * iqr && *v <= q3 + 1.5 * iqr;
        let lo = s
            .values
            .iter()
            .copied()
            .filter(inside)
            .fold(f64::INFINITY, f64::min)
            .min(q1);
        let hi = s
            .values
            .iter()
            .copied()
            .filter(inside)
            .fold(f64::NEG_INFINITY, f64::max)
            .max(q3);
        let c = colour(i);
        let mut body = Rectangle::new(
            [
                (SegmentValue::Exact(i), q1),
                (SegmentValue::Exact(i + 1), q3),
            ],
            c.mix(0.25).filled(),
        );
        body.set_margin(0, 0, 20, 20);
        let mut outline = Rectangle::new(
            [
                (SegmentValue::Exact(i), q1),
                (SegmentValue::Exact(i + 1), q3),
            ],
            c.stroke_width(2),
        );
        outline.set_margin(0, 0, 20, 20);
        let half_line = 0.004 * upper(max);
        let mut median = Rectangle::new(
            [
                (SegmentValue::Exact(i), med - half_line),
                (SegmentValue::Exact(i + 1), med + half_line),
            ],
            c.filled(),
        );
        median.set_margin(0, 0, 20, 20);
        chart.draw_series([body, outline, median])?;
        chart.draw_series([
            PathElement::new(
                vec![
                    (SegmentValue::CenterOf(i), q3),
                    (SegmentValue::CenterOf(i), hi),
                ],
                c.stroke_width(2),
            ),
            PathElement::new(
                vec![
                    (SegmentValue::CenterOf(i), q1),
                    (SegmentValue::CenterOf(i), lo),
                ],
                c.stroke_width(2),
            ),
        ])?;
        chart.draw_series(
            s.values
                .iter()
                .filter(|v| !inside(v))
                .map(|&v| Circle::new((SegmentValue::CenterOf(i), v), 3, c.filled())),
        )?;
    }
    root.present()?;
    Ok(())
}

/// Histogram (translucent bars) with a kernel density estimate (solid line) per series
/// (Fig. 6/7, panel 2).
pub fn histogram_kde(path: &Path, title: &str, x_desc: &str, series: &[Series<'_>]) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let max = upper(
        series
            .iter()
            .flat_map(|s| s.values.iter().copied())
            .fold(0.0, f64::max),
    );
    const BINS: usize = 20;
    let width = max / BINS as f64;
    let xs: Vec<f64> = (0..=200).map(|i| max * i as f64 / 200.0).collect();
    let mut densities = Vec::new();
    let mut peak: f64 = 0.0;
    for s in series {
        let mut counts = [0usize; BINS];
        for &v in &s.values {
            counts[((v / width) as usize).min(BINS - 1)] += 1;
        }
        let n = s.values.len().max(1) as f64;
        let hist: Vec<f64> = counts.iter().map(|&c| c as f64 / (n * width)).collect();
        let density = kde(&s.values, &xs);
        peak = hist.iter().chain(&density).copied().fold(peak, f64::max);
        densities.push((hist, density));
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..max, 0.0..upper(peak))?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc("density (1/s)")
        .draw()?;
    for (i, (s, (hist, density))) in series.iter().zip(&densities).enumerate() {
        let c = colour(i);
        chart.draw_series(hist.iter().enumerate().map(|(b, &h)| {
            Rectangle::new(
                [(b as f64 * width, 0.0), ((b + 1) as f64 * width, h)],
                c.mix(0.25).filled(),
            )
        }))?;
        chart
            .draw_series(LineSeries::new(
                xs.iter().copied().zip(density.iter().copied()),
                c.stroke_width(2),
            ))?
            .label(s.label)
            .legend(move |(x, y)| legend_line(x, y, c));
    }
    draw_legend(&mut chart)?;
    root.present()?;
    Ok(())
}

/// Mean relative MIP gap over time with its 99 % confidence band (Fig. 6/7, panel 3).
pub fn gap_over_time(
    path: &Path,
    title: &str,
    series: &[(&str, Vec<GapTrace>)],
    horizon_secs: f64,
) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let horizon = horizon_secs.max(1e-3);
    let grid: Vec<f64> = (0..=200).map(|i| horizon * i as f64 / 200.0).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..horizon, 0.0..105.0)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("relative MIP gap (%)")
        .draw()?;
    for (i, (label, traces)) in series.iter().enumerate() {
        if traces.is_empty() {
            continue;
        }
        let c = colour(i);
        let curve = mean_gap_curve(traces, &grid);
        let band: Vec<(f64, f64)> = curve
            .iter()
            .map(|&(t, m, hw)| (t, 100.0 * (m + hw).min(1.0)))
            .chain(
                curve
                    .iter()
                    .rev()
                    .map(|&(t, m, hw)| (t, 100.0 * (m - hw).max(0.0))),
            )
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.2).filled())))?;
        chart
            .draw_series(LineSeries::new(
                curve.iter().map(|&(t, m, _)| (t, 100.0 * m)),
                c.stroke_width(2),
            ))?
            .label(*label)
            .legend(move |(x, y)| legend_line(x, y, c));
    }
    draw_legend(&mut chart)?;
    root.present()?;
    Ok(())
}

/// One solve's anytime curve: its incumbent's objective and its lower bound over time, each a
/// list of (seconds, value).
pub struct Anytime<'a> {
    /// Legend label (the instance).
    pub label: &'a str,
    /// The incumbent's objective.
    pub incumbent: Vec<(f64, f64)>,
    /// The lower bound.
    pub bound: Vec<(f64, f64)>,
}

/// Earliest time on the anytime figure's log axis (s).
const ANYTIME_FROM_SECS: f64 = 0.01;

/// The anytime curves of a few solves: the incumbent (solid) and the bound (thin) against
/// time on a log axis, one colour per solve, each held to `horizon_secs`.
pub fn anytime(path: &Path, title: &str, curves: &[Anytime<'_>], horizon_secs: f64) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let values = curves
        .iter()
        .flat_map(|c| c.incumbent.iter().chain(&c.bound).map(|p| p.1));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (lo, hi) = if lo.is_finite() {
        (lo, hi.max(lo + 1e-6))
    } else {
        (0.0, 1.0)
    };
    let pad = 0.05 * (hi - lo);
    let end = horizon_secs.max(ANYTIME_FROM_SECS * 10.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d((ANYTIME_FROM_SECS..end).log_scale(), (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("time (s, log)")
        .y_desc("objective")
        .draw()?;
    // A step function held from each report to the next, and to the end.
    let steps = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for (k, &(t, v)) in points.iter().enumerate() {
            let t = t.max(ANYTIME_FROM_SECS);
            out.push((t, v));
            let next = points
                .get(k + 1)
                .map_or(end, |p| p.0.max(ANYTIME_FROM_SECS));
            out.push((next, v));
        }
        out
    };
    for (i, c) in curves.iter().enumerate() {
        let colour = colour(i);
        chart
            .draw_series(LineSeries::new(steps(&c.incumbent), colour.stroke_width(2)))?
            .label(c.label)
            .legend(move |(x, y)| legend_line(x, y, colour));
        chart.draw_series(LineSeries::new(
            steps(&c.bound),
            colour.mix(0.6).stroke_width(1),
        ))?;
    }
    draw_legend(&mut chart)?;
    root.present()?;
    Ok(())
}

/// Bar chart of the mean per series with 99 % confidence intervals (Fig. 6/7, panels 4–5).
pub fn bars_ci(path: &Path, title: &str, y_desc: &str, series: &[Series<'_>]) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let stats: Vec<(f64, f64)> = series
        .iter()
        .map(|s| mean_ci99(&s.values).unwrap_or((0.0, 0.0)))
        .collect();
    let max = stats.iter().map(|(m, h)| m + h).fold(0.0, f64::max);
    let mut chart = category_chart(&root, title, y_desc, series, max)?;
    for (i, &(m, hw)) in stats.iter().enumerate() {
        let c = colour(i);
        let mut bar = Rectangle::new(
            [
                (SegmentValue::Exact(i), 0.0),
                (SegmentValue::Exact(i + 1), m),
            ],
            c.mix(0.8).filled(),
        );
        bar.set_margin(0, 0, 25, 25);
        chart.draw_series(std::iter::once(bar))?;
        chart.draw_series(std::iter::once(ErrorBar::new_vertical(
            SegmentValue::CenterOf(i),
            (m - hw).max(0.0),
            m,
            m + hw,
            BLACK.stroke_width(3),
            16,
        )))?;
    }
    root.present()?;
    Ok(())
}

/// Values of one series at each N_stp of a sweep.
pub type SweepPoints = Vec<(u64, Vec<f64>)>;

/// A value against N_stp per series, mean with its 99 % band (Figs. 8–9).
pub fn sweep(path: &Path, title: &str, y_desc: &str, series: &[(&str, SweepPoints)]) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let steps: Vec<u64> = series
        .iter()
        .flat_map(|(_, pts)| pts.iter().map(|(n, _)| *n))
        .collect();
    let (lo, hi) = (
        steps.iter().copied().min().unwrap_or(0) as f64,
        steps.iter().copied().max().unwrap_or(1) as f64,
    );
    let curves: Vec<Vec<(f64, f64, f64)>> = series
        .iter()
        .map(|(_, pts)| {
            pts.iter()
                .filter_map(|(n, v)| mean_ci99(v).map(|(m, hw)| (*n as f64, m, hw)))
                .collect()
        })
        .collect();
    let max = curves
        .iter()
        .flatten()
        .map(|(_, m, hw)| m + hw)
        .fold(0.0, f64::max);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(lo..hi.max(lo + 1.0), 0.0..upper(max))?;
    chart
        .configure_mesh()
        .x_desc("N_stp (steps)")
        .y_desc(y_desc)
        .draw()?;
    for (i, ((label, _), curve)) in series.iter().zip(&curves).enumerate() {
        let c = colour(i);
        let band: Vec<(f64, f64)> = curve
            .iter()
            .map(|&(x, m, hw)| (x, m + hw))
            .chain(curve.iter().rev().map(|&(x, m, hw)| (x, (m - hw).max(0.0))))
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.2).filled())))?;
        chart
            .draw_series(LineSeries::new(
                curve.iter().map(|&(x, m, _)| (x, m)),
                c.stroke_width(2),
            ))?
            .label(*label)
            .legend(move |(x, y)| legend_line(x, y, c));
        chart.draw_series(
            curve
                .iter()
                .map(|&(x, m, _)| Circle::new((x, m), 3, c.filled())),
        )?;
    }
    draw_legend(&mut chart)?;
    root.present()?;
    Ok(())
}

/// One model's change of median time against the Baseline (percent), ours and the paper's.
pub struct VersusPaper {
    /// The category: number of deliveries and model label.
    pub label: String,
    /// This run's change, if it can be said.
    pub ours: Option<f64>,
    /// The paper's claim, if it makes one.
    pub paper: Option<f64>,
}

/// The main figure: per number of deliveries and model, this run's change of median time
/// against the Baseline beside the paper's claimed change, as pairs of bars from zero.
pub fn versus_paper(path: &Path, title: &str, rows: &[VersusPaper]) -> DrawResult {
    let root = SVGBackend::new(path, (SIZE.0 + 200, SIZE.1)).into_drawing_area();
    root.fill(&WHITE)?;
    let values: Vec<f64> = rows
        .iter()
        .flat_map(|r| [r.ours, r.paper])
        .flatten()
        .collect();
    let lo = values.iter().copied().fold(0.0, f64::min);
    let hi = values.iter().copied().fold(0.0, f64::max);
    let pad = 0.1 * (hi - lo).max(10.0);
    let labels: Vec<String> = rows.iter().map(|r| r.label.clone()).collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(60)
        .y_label_area_size(80)
        .build_cartesian_2d(category_range(rows.len()), (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("deliveries: model")
        .y_desc("median time against the Baseline (%)")
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => labels.get(*i).cloned().unwrap_or_default(),
            _ => String::new(),
        })
        .draw()?;
    chart.draw_series(std::iter::once(PathElement::new(
        vec![
            (SegmentValue::Exact(0), 0.0),
            (SegmentValue::Exact(rows.len()), 0.0),
        ],
        BLACK.stroke_width(1),
    )))?;
    // Pixels of one category (the plot's width less the label area and margins), and of the
    // gaps at its outside and in its middle.
    let category_px = (f64::from(SIZE.0 + 200) - 110.0) / rows.len().max(1) as f64;
    let (outer, inner) = ((0.12 * category_px) as u32, (0.5 * category_px) as u32);
    for (which, (name, c)) in [
        ("this run (HiGHS)", colour(0)),
        ("the paper (Gurobi)", colour(1)),
    ]
    .into_iter()
    .enumerate()
    {
        // The left half of each category is this run's bar, the right half the paper's.
        let bars = rows.iter().enumerate().filter_map(|(i, r)| {
            let v = if which == 0 { r.ours } else { r.paper }?;
            let mut bar = Rectangle::new(
                [
                    (SegmentValue::Exact(i), 0.0),
                    (SegmentValue::Exact(i + 1), v),
                ],
                c.mix(0.85).filled(),
            );
            let (left, right) = if which == 0 {
                (outer, inner)
            } else {
                (inner, outer)
            };
            bar.set_margin(0, 0, left, right);
            Some(bar)
        });
        chart
            .draw_series(bars)?
            .label(name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 15, y + 5)], c.filled()));
    }
    draw_legend(&mut chart)?;
    root.present()?;
    Ok(())
}
