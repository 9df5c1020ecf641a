//! The report's figures as SVG, one per figure of the paper's evaluation (Figs. 6–9).

use std::path::Path;

use plotters::coord::ranged1d::{AsRangedCoord, SegmentValue, ValueFormatter};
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
    /// The values, the censored ones included (at the value recorded for them).
    pub values: Vec<f64>,
    /// The values of solves stopped by their time limit: censored, known only to be at least
    /// this. Drawn as crosses and counted above their box.
    pub censored: Vec<f64>,
}

/// The value axis of a figure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// From 0, linear.
    Linear,
    /// Logarithmic, over the positive values (times that span milliseconds to minutes).
    Log,
}

/// The range of a log axis that holds every positive value of `values`, with a little room.
fn log_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if lo.is_finite() {
        (lo / LOG_PAD)..(hi.max(lo * 10.0) * LOG_PAD)
    } else {
        1e-3..1.0
    }
}

/// A log axis over `range` whose labelled ticks are 1, 2 and 5 times a power of ten and whose
/// light mesh lines are every integer multiple of one: plotters' own log ticks leave whole
/// decades unlabelled.
fn log_axis(
    range: std::ops::Range<f64>,
) -> plotters::coord::combinators::WithKeyPoints<plotters::coord::combinators::LogCoord<f64>> {
    let (from, to) = (
        range.start.log10().floor() as i32,
        range.end.log10().ceil() as i32,
    );
    let within = |v: &f64| range.start <= *v && *v <= range.end;
    let multiples = |ms: &'static [f64]| {
        (from..=to).flat_map(move |e| ms.iter().map(move |m| m * 10f64.powi(e)))
    };
    let bold: Vec<f64> = multiples(&[1.0, 2.0, 5.0]).filter(within).collect();
    let light: Vec<f64> = multiples(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
        .filter(within)
        .collect();
    range
        .log_scale()
        .with_key_points(bold)
        .with_light_points(light)
}

/// A tick label of a log axis: as many decimals as the value's decade needs, no float noise.
fn log_tick(v: &f64) -> String {
    let decimals = (-v.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

/// Room at either end of a log axis (a factor).
const LOG_PAD: f64 = 1.5;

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

/// Draws the legend of a chart with labelled series, boxed at `position` (plotters' default is
/// the middle of the right side; a figure that keeps room above its data puts it at the top).
fn draw_legend<
    'a,
    'b: 'a,
    X: plotters::coord::ranged1d::Ranged,
    Y: plotters::coord::ranged1d::Ranged,
>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
) -> DrawResult {
    chart
        .configure_series_labels()
        .position(position)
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

/// The category axis: one segment per series.
type CategoryAxis =
    plotters::coord::ranged1d::SegmentedCoord<plotters::coord::types::RangedCoordusize>;

/// A chart with one category per series along x and values along a `Y` axis, drawn into an SVG.
type CategoryChart<'a, 'b, Y> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<CategoryAxis, Y>>;

/// A chart with one category per series along x (labelled with the series' labels) and the
/// value axis `y` (`0.0..max`, or a [`log_axis`] when `scale` says so).
fn category_chart<'a, 'b, Y>(
    root: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    title: &str,
    y_desc: &str,
    series: &[Series<'_>],
    y: Y,
    scale: Scale,
) -> Result<CategoryChart<'a, 'b, Y::CoordDescType>, Box<dyn std::error::Error>>
where
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(80)
        .build_cartesian_2d(category_range(series.len()), y)?;
    let labels: Vec<String> = series.iter().map(|s| s.label.to_string()).collect();
    let category = |v: &SegmentValue<usize>| match v {
        SegmentValue::CenterOf(i) => labels.get(*i).cloned().unwrap_or_default(),
        _ => String::new(),
    };
    let mut mesh = chart.configure_mesh();
    mesh.disable_x_mesh()
        .x_desc("model")
        .y_desc(y_desc)
        .x_label_formatter(&category);
    if scale == Scale::Log {
        mesh.y_label_formatter(&log_tick);
    }
    mesh.draw()?;
    Ok(chart)
}

/// Boxplot of a value per series (Fig. 6/7, panel 1): the box spans the quartiles, the line
/// is the median, the whiskers reach the most extreme values within 1.5 IQR of the box, and
/// the points beyond are drawn one by one. Censored values are crosses, counted above the box
/// ("k stopped"); the quartiles count them at their recorded value, a lower bound.
pub fn boxplot(
    path: &Path,
    title: &str,
    y_desc: &str,
    series: &[Series<'_>],
    scale: Scale,
) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let all = || series.iter().flat_map(|s| s.values.iter().copied());
    match scale {
        Scale::Linear => {
            let top = upper(all().fold(0.0, f64::max) * CENSOR_ROOM);
            let mut chart = category_chart(&root, title, y_desc, series, 0.0..top, Scale::Linear)?;
            draw_boxes(&mut chart, series, top, Scale::Linear, top)?;
        }
        Scale::Log => {
            let range = log_range(all());
            let top = range.end / LOG_PAD.sqrt();
            let mut chart = category_chart(
                &root,
                title,
                y_desc,
                series,
                log_axis(range.clone()),
                Scale::Log,
            )?;
            let measure = (range.end / range.start).ln();
            draw_boxes(&mut chart, series, top, Scale::Log, measure)?;
        }
    }
    root.present()?;
    Ok(())
}

/// Room above the highest value of a linear boxplot for the censored counts (a factor).
const CENSOR_ROOM: f64 = 1.08;

/// Draws the boxes of [`boxplot`] into `chart`; `top` is where the censored counts go, and
/// `measure` the value axis' length in its own measure (its span, or the logarithm of its
/// ratio), so that the median line is as thick on either scale.
fn draw_boxes<Y: plotters::coord::ranged1d::Ranged<ValueType = f64>>(
    chart: &mut CategoryChart<'_, '_, Y>,
    series: &[Series<'_>],
    top: f64,
    scale: Scale,
    measure: f64,
) -> DrawResult {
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
        let bar = |from: f64, to: f64, style: ShapeStyle| {
            let mut r = Rectangle::new(
                [
                    (SegmentValue::Exact(i), from),
                    (SegmentValue::Exact(i + 1), to),
                ],
                style,
            );
            r.set_margin(0, 0, 20, 20);
            r
        };
        let half = MEDIAN_HALF_WIDTH * measure;
        let (m_lo, m_hi) = match scale {
            Scale::Linear => (med - half, med + half),
            Scale::Log => (med * (-half).exp(), med * half.exp()),
        };
        chart.draw_series([
            bar(q1, q3, c.mix(0.25).filled()),
            bar(q1, q3, c.stroke_width(2)),
            bar(m_lo, m_hi, c.filled()),
        ])?;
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
        let uncensored_outliers = s
            .values
            .iter()
            .filter(|v| !inside(v) && !s.censored.contains(v));
        chart.draw_series(
            uncensored_outliers
                .map(|&v| Circle::new((SegmentValue::CenterOf(i), v), 3, c.filled())),
        )?;
        if s.censored.is_empty() {
            continue;
        }
        chart.draw_series(
            s.censored
                .iter()
                .map(|&v| Cross::new((SegmentValue::CenterOf(i), v), 5, BLACK.stroke_width(2))),
        )?;
        chart.draw_series(std::iter::once(Text::new(
            format!("× {} of {} stopped", s.censored.len(), s.values.len()),
            (SegmentValue::CenterOf(i), top),
            ("sans-serif", 13).into_font().color(&BLACK).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Top,
                ),
            ),
        )))?;
    }
    Ok(())
}

/// Half the median line's thickness, as a share of the value axis' measure.
const MEDIAN_HALF_WIDTH: f64 = 0.004;

/// Histogram (translucent bars) with a kernel density estimate (solid line) per series
/// (Fig. 6/7, panel 2), over a log axis: times span milliseconds to minutes, so the bins are
/// equal in the logarithm and the density is per decade. Censored values are binned at their
/// recorded value, and the legend counts them.
pub fn histogram_kde(path: &Path, title: &str, x_desc: &str, series: &[Series<'_>]) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let range = log_range(series.iter().flat_map(|s| s.values.iter().copied()));
    let (lo, hi) = (range.start.log10(), range.end.log10());
    const BINS: usize = 24;
    let width = (hi - lo) / BINS as f64;
    let grid: Vec<f64> = (0..=200)
        .map(|i| lo + (hi - lo) * i as f64 / 200.0)
        .collect();
    let mut densities = Vec::new();
    let mut peak: f64 = 0.0;
    for s in series {
        let logs: Vec<f64> = s
            .values
            .iter()
            .filter(|v| **v > 0.0)
            .map(|v| v.log10())
            .collect();
        let mut counts = [0usize; BINS];
        for &v in &logs {
            counts[(((v - lo) / width) as usize).min(BINS - 1)] += 1;
        }
        let n = logs.len().max(1) as f64;
        let hist: Vec<f64> = counts.iter().map(|&c| c as f64 / (n * width)).collect();
        let density = kde(&logs, &grid);
        peak = hist.iter().chain(&density).copied().fold(peak, f64::max);
        densities.push((hist, density));
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(log_axis(range), 0.0..upper(peak) * LEGEND_ROOM)?;
    chart
        .configure_mesh()
        .x_desc(format!("{x_desc} (log)"))
        .x_label_formatter(&log_tick)
        .y_desc("density (per decade)")
        .draw()?;
    let at = |log10: f64| 10f64.powf(log10);
    for (i, (s, (hist, density))) in series.iter().zip(&densities).enumerate() {
        let c = colour(i);
        chart.draw_series(hist.iter().enumerate().map(|(b, &h)| {
            Rectangle::new(
                [
                    (at(lo + b as f64 * width), 0.0),
                    (at(lo + (b + 1) as f64 * width), h),
                ],
                c.mix(0.25).filled(),
            )
        }))?;
        let label = if s.censored.is_empty() {
            s.label.to_string()
        } else {
            format!("{} ({} stopped by the limit)", s.label, s.censored.len())
        };
        chart
            .draw_series(LineSeries::new(
                grid.iter().map(|&x| at(x)).zip(density.iter().copied()),
                c.stroke_width(2),
            ))?
            .label(label)
            .legend(move |(x, y)| legend_line(x, y, c));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}

/// Room above the highest curve for the legend (a factor of the value axis).
const LEGEND_ROOM: f64 = 1.45;

/// Mean relative MIP gap over time with its 99 % confidence band (Fig. 6/7, panel 3), time on
/// a log axis.
pub fn gap_over_time(
    path: &Path,
    title: &str,
    series: &[(&str, Vec<GapTrace>)],
    horizon_secs: f64,
) -> DrawResult {
    let root = SVGBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE)?;
    let horizon = horizon_secs.max(ANYTIME_FROM_SECS * 10.0);
    // Log-spaced: the first second holds most of what a fast model does.
    let ratio = horizon / ANYTIME_FROM_SECS;
    let grid: Vec<f64> = (0..=200)
        .map(|i| ANYTIME_FROM_SECS * ratio.powf(i as f64 / 200.0))
        .collect();
    let mut chart = ChartBuilder::on(&root)
        .caption(title, TITLE)
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(log_axis(ANYTIME_FROM_SECS..horizon), 0.0..105.0)?;
    chart
        .configure_mesh()
        .x_desc("time (s, log)")
        .x_label_formatter(&log_tick)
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
    draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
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
        .build_cartesian_2d(log_axis(ANYTIME_FROM_SECS..end), (lo - pad)..(hi + pad))?;
    chart
        .configure_mesh()
        .x_desc("time (s, log)")
        .x_label_formatter(&log_tick)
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
    draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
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
    let mut chart = category_chart(&root, title, y_desc, series, 0.0..upper(max), Scale::Linear)?;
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
    draw_legend(&mut chart, SeriesLabelPosition::MiddleRight)?;
    root.present()?;
    Ok(())
}

/// Room above the highest bar of the main figure for its legend, as a share of the bars' span.
const VERSUS_LEGEND_ROOM: f64 = 0.3;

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
/// `solver` names this run's backend in the legend, which sits in room kept above the bars.
pub fn versus_paper(path: &Path, title: &str, solver: &str, rows: &[VersusPaper]) -> DrawResult {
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
        .build_cartesian_2d(
            category_range(rows.len()),
            (lo - pad)..(hi + pad + VERSUS_LEGEND_ROOM * (hi - lo).max(10.0)),
        )?;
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
    let ours = format!("this run ({solver})");
    for (which, (name, c)) in [
        (ours.as_str(), colour(0)),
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
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}
