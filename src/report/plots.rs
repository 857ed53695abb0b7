//! The report's plots (plotters), each as SVG and PNG: learning curves (small multiples, one
//! panel per vocabulary) and seeds at full success per head, BDI per vocabulary and head, a
//! robustness heat map over the grounds with its colour bar, knockdown class histograms.
//! Text is drawn with DejaVu Sans, bundled in `assets/fonts/` and compiled into the binary, so
//! the plots never depend on the machine's fonts and are always drawn.

use std::path::Path;
use std::sync::Once;

use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::stats::quantile;
use super::table2::head_letter;
use super::{GridResults, ReportDocument, ReportError};
use crate::experiment::results::{atomic_write, atomic_write_via};
use crate::learning::LearningResult;
use crate::robot::{Head, Posture};

/// The one font family of every plot, registered with plotters from the bundled file by
/// [`register_font`]. Bitmaps are drawn with the bundled glyphs; SVGs carry the name as their
/// CSS `font-family`, so a viewer without DejaVu Sans falls back to its sans-serif.
pub(crate) const FONT: &str = "DejaVu Sans, sans-serif";

/// DejaVu Sans 2.37 (assets/fonts/README.md; Bitstream Vera licence, LICENSE-DejaVu.txt).
const DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font under [`FONT`], once per process; every drawing path calls it
/// before it draws text.
pub(crate) fn register_font() {
    static REGISTER: Once = Once::new();
    REGISTER.call_once(|| {
        let parsed = plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok();
        assert!(parsed, "the bundled assets/fonts/DejaVuSans.ttf parses");
    });
}

/// Six distinguishable colours, one per vocabulary (Okabe–Ito).
/// Okabe–Ito's colour-blind-safe palette, ordered so that the six vocabularies (the first six)
/// never pair two alike hues of alike lightness: blue, orange, bluish green, reddish purple,
/// black, sky blue (light against V1's dark blue); vermillion and yellow after them.
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(0, 0, 0),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
    RGBColor(240, 228, 66),
];

pub(crate) fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The other vocabularies' medians behind each learning panel.
const OTHERS: RGBColor = RGBColor(200, 200, 200);
/// A heat map cell without a value.
const NO_VALUE: RGBColor = RGBColor(220, 220, 220);

pub(crate) type DrawResult = Result<(), String>;

macro_rules! t {
    ($e:expr) => {
        $e.map_err(|e| e.to_string())?
    };
}

/// One plot, drawable on any backend.
pub(crate) trait Plot {
    fn name(&self) -> String;
    fn size(&self) -> (u32, u32) {
        (900, 540)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// Writes `plot` as `<name>.svg` and `<name>.png` in `dir`, each atomically (as the cells): the
/// SVG drawn in memory, the PNG encoded to a temporary name in `dir`, then synced and renamed,
/// so a kill never leaves a half-drawn plot under its final name.
pub(crate) fn write_plot(
    dir: &Path,
    plot: &impl Plot,
    written: &mut Vec<String>,
) -> Result<(), ReportError> {
    register_font();
    let name = plot.name();
    let err = |path: &Path, message: String| ReportError::Plot {
        path: path.to_owned(),
        message,
    };
    let svg = dir.join(format!("{name}.svg"));
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, plot.size()).into_drawing_area();
        plot.draw(&root).map_err(|m| err(&svg, m))?;
        root.present().map_err(|e| err(&svg, e.to_string()))?;
    }
    atomic_write(&svg, text.as_bytes()).map_err(|e| err(&svg, e.to_string()))?;
    let png = dir.join(format!("{name}.png"));
    atomic_write_via(&png, |tmp| {
        let root = BitMapBackend::new(tmp, plot.size()).into_drawing_area();
        plot.draw(&root)?;
        root.present().map_err(|e| e.to_string())
    })
    .map_err(|e| err(&png, e.to_string()))?;
    written.push(format!("{name}.svg"));
    written.push(format!("{name}.png"));
    Ok(())
}

/// Before writing plots into `dir`: the font registered and the folder made.
pub(crate) fn prepare_dir(dir: &Path) -> Result<(), ReportError> {
    register_font();
    std::fs::create_dir_all(dir).map_err(|e| ReportError::Write {
        path: dir.to_owned(),
        source: e,
    })
}

/// Writes every plot into `dir`; returns the file names.
pub fn write_all(
    results: &GridResults,
    doc: &ReportDocument,
    dir: &Path,
) -> Result<Vec<String>, ReportError> {
    prepare_dir(dir)?;
    let mut written = Vec::new();
    for &head in &results.heads {
        let curves = LearningCurves::new(results, head);
        if !curves.series.is_empty() {
            write_plot(dir, &curves, &mut written)?;
        }
    }
    for &head in &results.heads {
        let survival = Survival::new(results, head);
        if !survival.series.is_empty() {
            write_plot(dir, &survival, &mut written)?;
        }
    }
    let bdi = bdi_bars(results, doc);
    if !bdi.is_empty() {
        write_plot(dir, &bdi, &mut written)?;
    }
    let heat = RobustnessHeat::new(results);
    if !heat.rows.is_empty() && !heat.grounds.is_empty() {
        write_plot(dir, &heat, &mut written)?;
    }
    let knock = knockdown_bars(results);
    if !knock.is_empty() {
        write_plot(dir, &knock, &mut written)?;
    }
    Ok(written)
}

/// A tick of a counted quantity (episodes, knockdowns): "20", not "20.0".
fn whole_tick(value: f64) -> String {
    format!("{value:.0}")
}

/// The series' labels in a framed box at `at`, the same style on every plot.
pub(crate) fn framed_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    at: SeriesLabelPosition,
) -> DrawResult
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate,
{
    t!(chart
        .configure_series_labels()
        .position(at)
        .label_font((FONT, 13))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw());
    Ok(())
}

/// How a legend entry is marked.
enum Swatch {
    /// A short line in this style.
    Line(ShapeStyle),
    /// A filled block.
    Block(ShapeStyle),
}

/// A legend in a strip of its own, its entries centred left to right, so that it hides no
/// data.
fn legend_strip<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    items: &[(String, Swatch)],
) -> DrawResult {
    const MARKER: i32 = 26;
    const GAP: i32 = 34;
    let style = (FONT, 13)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let mut widths = Vec::with_capacity(items.len());
    for (label, _) in items {
        widths.push(t!(strip.estimate_text_size(label, &style)).0 as i32);
    }
    let total =
        widths.iter().map(|w| MARKER + w).sum::<i32>() + GAP * (items.len() as i32 - 1).max(0);
    let (w, h) = strip.dim_in_pixel();
    let (mut x, y) = ((w as i32 - total).max(0) / 2, h as i32 / 2);
    for ((label, swatch), tw) in items.iter().zip(widths) {
        match swatch {
            Swatch::Line(s) => t!(strip.draw(&PathElement::new(vec![(x, y), (x + 20, y)], *s))),
            Swatch::Block(s) => t!(strip.draw(&Rectangle::new([(x, y - 6), (x + 20, y + 6)], *s))),
        }
        t!(strip.draw(&Text::new(label.clone(), (x + MARKER, y), style.clone())));
        x += MARKER + tw + GAP;
    }
    Ok(())
}

/// Rows and columns of a grid of `n` panels, at most three to a row.
fn panel_grid(n: usize) -> (usize, usize) {
    let cols = n.clamp(1, 3);
    (n.div_ceil(cols).max(1), cols)
}

/// (episode, median, 25th percentile, 75th percentile) over seeds of the greedy success share.
type CurvePoint = (f64, f64, f64, f64);

/// The median and quartiles over seeds at each evaluation (`stats::quantile`, linear between
/// order statistics); `per_seed[s][k]` is seed `s`'s share at evaluation `k`. An evaluation no
/// seed has gives no point.
fn quartile_curve(eval_episodes: &[usize], per_seed: &[Vec<f64>]) -> Vec<CurvePoint> {
    eval_episodes
        .iter()
        .enumerate()
        .filter_map(|(k, &e)| {
            let at: Vec<f64> = per_seed.iter().filter_map(|s| s.get(k).copied()).collect();
            let q = |p| quantile(&at, p);
            Some((e as f64, q(0.5)?, q(0.25)?, q(0.75)?))
        })
        .collect()
}

/// Greedy success over training episodes per head, one panel per vocabulary: the median over
/// seeds with an interquartile band, the other vocabularies' medians in grey behind it, the
/// same axes in every panel.
struct LearningCurves {
    head: Head,
    episodes: f64,
    /// Seeds per vocabulary, when every vocabulary has the same number.
    seeds: Option<usize>,
    /// (vocabulary, points).
    series: Vec<(String, Vec<CurvePoint>)>,
}

impl LearningCurves {
    fn new(results: &GridResults, head: Head) -> LearningCurves {
        let mut series = Vec::new();
        let mut seeds = Vec::new();
        let mut episodes: f64 = 1.0;
        for v in &results.vocabularies {
            let Some(l) = results.flat_cell(v, head).and_then(|c| c.learning.as_ref()) else {
                continue;
            };
            episodes = episodes.max(l.episodes as f64);
            seeds.push(l.runs.len());
            series.push((v.clone(), Self::curve(l)));
        }
        seeds.dedup();
        LearningCurves {
            head,
            episodes,
            seeds: (seeds.len() == 1).then(|| seeds[0]),
            series,
        }
    }

    fn curve(l: &LearningResult) -> Vec<CurvePoint> {
        let per_seed: Vec<Vec<f64>> = l
            .runs
            .iter()
            .map(|r| r.evaluations.iter().map(|e| e.success).collect())
            .collect();
        quartile_curve(&l.eval_episodes, &per_seed)
    }

    const PANEL_PX: u32 = 290;
}

impl Plot for LearningCurves {
    fn name(&self) -> String {
        format!("learning_{}", self.head)
    }
    fn size(&self) -> (u32, u32) {
        let (rows, _) = panel_grid(self.series.len());
        (1200, 80 + Self::PANEL_PX * rows as u32)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        t!(root.fill(&WHITE));
        let area = t!(root.titled(
            &format!(
                "Learning progress, {} head: greedy success share over the initial positions, \
                 per vocabulary",
                self.head
            ),
            (FONT, 17)
        ));
        let (strip, body) = area.split_vertically(30);
        let seeds = self
            .seeds
            .map_or("seeds".to_owned(), |n| format!("{n} seeds"));
        legend_strip(
            &strip,
            &[
                (
                    format!("median over {seeds}"),
                    Swatch::Line(BLACK.stroke_width(2)),
                ),
                (
                    "interquartile range over seeds (25th–75th percentile)".to_owned(),
                    Swatch::Block(BLACK.mix(0.22).filled()),
                ),
                (
                    "the other vocabularies' medians".to_owned(),
                    Swatch::Line(OTHERS.stroke_width(2)),
                ),
            ],
        )?;
        let (rows, cols) = panel_grid(self.series.len());
        let panels = body.split_evenly((rows, cols));
        let n = self.series.len();
        let x_tick = |e: &f64| whole_tick(*e);
        let y_tick = |s: &f64| format!("{s:.1}");
        for (i, ((v, pts), panel)) in self.series.iter().zip(&panels).enumerate() {
            let c = colour(i);
            // Every panel has the same label areas, so the plotting areas line up; only the
            // bottom row names the x axis and only the left column the y axis.
            let mut chart = t!(ChartBuilder::on(panel)
                .caption(v, (FONT, 15))
                .margin(8)
                .margin_right(20)
                .x_label_area_size(42)
                .y_label_area_size(58)
                .build_cartesian_2d(0.0..self.episodes, 0.0..1.05));
            let mut mesh = chart.configure_mesh();
            mesh.light_line_style(TRANSPARENT)
                .bold_line_style(BLACK.mix(0.12))
                .x_labels(8)
                .y_labels(6)
                .x_label_formatter(&x_tick)
                .y_label_formatter(&y_tick)
                .label_style((FONT, 12))
                .axis_desc_style((FONT, 13));
            if i + cols >= n {
                mesh.x_desc("training episodes");
            }
            if i % cols == 0 {
                mesh.y_desc("greedy success share");
            }
            t!(mesh.draw());
            for (_, other) in self.series.iter().enumerate().filter(|(j, _)| *j != i) {
                t!(chart.draw_series(LineSeries::new(
                    other.1.iter().map(|p| (p.0, p.1)),
                    OTHERS.stroke_width(1)
                )));
            }
            if pts.is_empty() {
                t!(chart.draw_series(std::iter::once(Text::new(
                    "no greedy evaluations recorded",
                    (self.episodes / 2.0, 0.5),
                    (FONT, 13)
                        .into_font()
                        .color(&BLACK)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))));
                continue;
            }
            let mut band: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.3)).collect();
            band.extend(pts.iter().rev().map(|p| (p.0, p.2)));
            t!(chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.28).filled()))));
            t!(chart.draw_series(LineSeries::new(
                pts.iter().map(|p| (p.0, p.1)),
                c.stroke_width(2)
            )));
        }
        Ok(())
    }
}

/// Per vocabulary, the share of learning seeds whose greedy policy already solves every
/// initial position after each number of training episodes (a survival curve of "not yet").
struct Survival {
    head: Head,
    episodes: usize,
    /// (vocabulary, seeds' episodes to full success, `None`: never).
    series: Vec<(String, Vec<Option<usize>>)>,
}

impl Survival {
    fn new(results: &GridResults, head: Head) -> Survival {
        let mut series = Vec::new();
        let mut episodes = 1;
        for v in &results.vocabularies {
            let Some(l) = results.flat_cell(v, head).and_then(|c| c.learning.as_ref()) else {
                continue;
            };
            episodes = episodes.max(l.episodes);
            series.push((v.clone(), l.episodes_to_full_success.clone()));
        }
        Survival {
            head,
            episodes,
            series,
        }
    }

    /// Line width of series `i` of `n`: 2 px for the last, 2 px more for each before it.
    fn width(i: usize, n: usize) -> u32 {
        2 + 2 * (n.saturating_sub(i + 1)) as u32
    }

    /// The step curve's corners: (episodes, share of seeds at full success by then).
    fn steps(seeds: &[Option<usize>], episodes: usize) -> Vec<(f64, f64)> {
        let n = seeds.len().max(1) as f64;
        let mut done: Vec<usize> = seeds.iter().flatten().copied().collect();
        done.sort_unstable();
        let mut pts = vec![(0.0, 0.0)];
        let mut share = 0.0;
        for (i, e) in done.iter().enumerate() {
            pts.push((*e as f64, share));
            share = (i + 1) as f64 / n;
            pts.push((*e as f64, share));
        }
        pts.push((episodes as f64, share));
        pts
    }
}

impl Plot for Survival {
    fn name(&self) -> String {
        format!("survival_{}", self.head)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        t!(root.fill(&WHITE));
        let area = t!(root.titled(
            &format!(
                "Learning seeds at full greedy success, {} head (share of seeds whose greedy \
                 policy solves every initial position)",
                self.head
            ),
            (FONT, 17)
        ));
        let (strip, body) = area.split_vertically(28);
        let items: Vec<(String, Swatch)> = self
            .series
            .iter()
            .enumerate()
            .map(|(i, (v, _))| {
                let width = Survival::width(i, self.series.len());
                (v.clone(), Swatch::Line(colour(i).stroke_width(width)))
            })
            .collect();
        legend_strip(&strip, &items)?;
        let mut chart = t!(ChartBuilder::on(&body)
            .margin(12)
            .margin_top(6)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..self.episodes as f64, 0.0..1.05));
        t!(chart
            .configure_mesh()
            .x_desc("training episodes")
            .x_label_formatter(&|e| whole_tick(*e))
            .y_desc("share of seeds at 100%")
            .label_style((FONT, 13))
            .draw());
        // Curves often coincide (every seed at full success): each is drawn narrower than the
        // one before, so that coinciding curves show as nested stripes, at their exact values.
        let n = self.series.len();
        for (i, (_, seeds)) in self.series.iter().enumerate() {
            t!(chart.draw_series(LineSeries::new(
                Survival::steps(seeds, self.episodes),
                colour(i).stroke_width(Survival::width(i, n))
            )));
        }
        Ok(())
    }
}

/// Bars in groups: one group per x label, one bar per series in each group.
struct GroupedBars {
    name: &'static str,
    caption: &'static str,
    /// What the groups are (the x axis).
    x_desc: &'static str,
    y_desc: &'static str,
    /// The values are counts: whole-number ticks.
    counts: bool,
    groups: Vec<String>,
    /// (series label, one value per group; `None`: no bar).
    series: Vec<(String, Vec<Option<f64>>)>,
}

impl GroupedBars {
    fn is_empty(&self) -> bool {
        self.series
            .iter()
            .all(|(_, v)| v.iter().all(Option::is_none))
    }
}

/// BDI per vocabulary, one bar per head.
fn bdi_bars(results: &GridResults, doc: &ReportDocument) -> GroupedBars {
    let series = results
        .heads
        .iter()
        .map(|&h| {
            let values = results
                .vocabularies
                .iter()
                .map(|v| {
                    doc.table
                        .values
                        .get(v)
                        .and_then(|r| r.bdi.get(head_letter(h)).copied())
                })
                .collect();
            (h.to_string(), values)
        })
        .collect();
    GroupedBars {
        name: "bdi",
        caption: "BDI per vocabulary and head (flat ground)",
        x_desc: "vocabulary",
        y_desc: "BDI",
        counts: false,
        groups: results.vocabularies.clone(),
        series,
    }
}

/// Toppled resting classes of the knockdowns in each head's start bank (flat ground).
fn knockdown_bars(results: &GridResults) -> GroupedBars {
    let series = results
        .heads
        .iter()
        .filter_map(|&h| {
            let l = results
                .vocabularies
                .iter()
                .find_map(|v| results.flat_cell(v, h).and_then(|c| c.learning.as_ref()))?;
            let counts = Posture::FALLEN
                .iter()
                .map(|p| Some(l.bank.get(p).copied().unwrap_or(0) as f64))
                .collect();
            Some((h.to_string(), counts))
        })
        .collect();
    GroupedBars {
        name: "knockdown_classes",
        x_desc: "resting class of the knockdown",
        caption: "Knockdowns per head (learner's start bank, flat: toppled and settled trials \
                  only, Upright not shown)",
        y_desc: "knockdowns",
        counts: true,
        groups: Posture::FALLEN.iter().map(|p| p.to_string()).collect(),
        series,
    }
}

impl Plot for GroupedBars {
    fn name(&self) -> String {
        self.name.into()
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        t!(root.fill(&WHITE));
        let top = self
            .series
            .iter()
            .flat_map(|(_, v)| v.iter().flatten())
            .fold(1.0, |a: f64, b| a.max(*b))
            * 1.15;
        let n = self.groups.len() as f64;
        let mut chart = t!(ChartBuilder::on(root)
            .caption(self.caption, (FONT, 16))
            .margin(12)
            .x_label_area_size(58)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..n, 0.0..top));
        let y_tick = |v: &f64| {
            if self.counts {
                whole_tick(*v)
            } else {
                format!("{v:.1}")
            }
        };
        // Counts: no more ticks than whole numbers in the range, so each tick is one.
        let y_labels = if self.counts {
            (top.floor() as usize + 1).clamp(2, 10)
        } else {
            10
        };
        t!(chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_labels(y_labels)
            .y_label_formatter(&y_tick)
            .y_desc(self.y_desc)
            .x_desc(self.x_desc)
            .label_style((FONT, 13))
            .draw());
        let width = 0.8 / self.series.len().max(1) as f64;
        let zero_font = (FONT, 12)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Bottom));
        for (j, (label, values)) in self.series.iter().enumerate() {
            let c = colour(j);
            let bars = values.iter().enumerate().filter_map(|(i, v)| {
                let x0 = i as f64 + 0.1 + j as f64 * width;
                v.map(|v| Rectangle::new([(x0, 0.0), (x0 + width * 0.95, v)], c.filled()))
            });
            t!(chart.draw_series(bars))
                .label(label.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
            // A zero would be no bar at all: a flat one in its colour and a "0" mark it.
            let zeros = values.iter().enumerate().filter(|(_, v)| **v == Some(0.0));
            for (i, _) in zeros {
                let x0 = i as f64 + 0.1 + j as f64 * width;
                let mark = EmptyElement::at((x0 + width * 0.475, 0.0))
                    + Rectangle::new([(-12, -3), (12, 0)], c.filled())
                    + Text::new("0", (0, -5), zero_font.clone());
                t!(chart.draw_series(std::iter::once(mark)));
            }
        }
        // The group labels below the axis line, in the x label area.
        t!(
            chart.draw_series(self.groups.iter().enumerate().map(|(i, g)| {
                EmptyElement::at((i as f64 + 0.5, 0.0))
                    + Text::new(
                        g.clone(),
                        (0, 8),
                        (FONT, 14)
                            .into_font()
                            .color(&BLACK)
                            .pos(Pos::new(HPos::Center, VPos::Top)),
                    )
            }))
        );
        framed_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    }
}

/// Robustness share per (vocabulary, head) and slope ground.
struct RobustnessHeat {
    grounds: Vec<String>,
    /// Rows per vocabulary (its heads), between which a gap is drawn.
    group: usize,
    /// (row label, per ground share or None).
    rows: Vec<(String, Vec<Option<f64>>)>,
}

impl RobustnessHeat {
    fn new(results: &GridResults) -> RobustnessHeat {
        let grounds: Vec<_> = results.grounds.iter().filter(|g| !g.is_flat()).collect();
        let mut rows = Vec::new();
        for v in &results.vocabularies {
            for &h in &results.heads {
                let shares = grounds
                    .iter()
                    .map(|g| {
                        results
                            .cell(v, h, g)
                            .and_then(|c| c.cell.robustness)
                            .and_then(|t| t.share())
                    })
                    .collect();
                rows.push((format!("{v} {h}"), shares));
            }
        }
        RobustnessHeat {
            grounds: grounds.iter().map(|g| g.name()).collect(),
            group: results.heads.len(),
            rows,
        }
    }

    const ROW_PX: u32 = 28;
    /// Above the cells, below the title: the column labels.
    const COLUMN_LABELS_PX: u32 = 30;
    /// Below the cells: the note on cells without a value.
    const NOTE_PX: u32 = 34;
    /// The colour bar's strip on the right, its ticks and label included.
    const BAR_STRIP_PX: u32 = 150;
    const MARGIN: u32 = 12;
}

fn heat_colour(share: f64) -> RGBColor {
    // White (0) to dark blue (1).
    let s = share.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * s).round() as u8;
    RGBColor(lerp(255.0, 8.0), lerp(255.0, 69.0), lerp(255.0, 148.0))
}

impl Plot for RobustnessHeat {
    fn name(&self) -> String {
        "robustness_heatmap".into()
    }
    fn size(&self) -> (u32, u32) {
        let rows = self.rows.len().max(4) as u32;
        (
            1000,
            40 + Self::COLUMN_LABELS_PX + Self::NOTE_PX + 2 * Self::MARGIN + Self::ROW_PX * rows,
        )
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        t!(root.fill(&WHITE));
        let area = t!(root.titled(
            "Robustness: share of flat solutions that still succeed (rows: vocabulary and \
             head; columns: slope ground, direction and degrees)",
            (FONT, 16),
        ));
        let (w, _) = area.dim_in_pixel();
        let (cells, bar) = area.split_horizontally(w.saturating_sub(Self::BAR_STRIP_PX));
        let (nx, ny) = (self.grounds.len() as f64, self.rows.len() as f64);
        let mut chart = t!(ChartBuilder::on(&cells)
            .margin(Self::MARGIN)
            .margin_top(Self::MARGIN + Self::COLUMN_LABELS_PX)
            .margin_bottom(Self::MARGIN + Self::NOTE_PX)
            .margin_left(120)
            .build_cartesian_2d(0.0..nx, 0.0..ny));
        let text = |h, v, c: &RGBColor| (FONT, 13).into_font().color(c).pos(Pos::new(h, v));
        for (r, (label, shares)) in self.rows.iter().enumerate() {
            let y = ny - r as f64 - 1.0;
            for (g, share) in shares.iter().enumerate() {
                let fill = share.map_or(NO_VALUE, heat_colour);
                t!(chart.draw_series(std::iter::once(Rectangle::new(
                    [(g as f64, y), (g as f64 + 1.0, y + 1.0)],
                    fill.filled()
                ))));
                let value = share.map_or("–".into(), |s| format!("{s:.2}"));
                let ink = if share.unwrap_or(0.0) > 0.55 {
                    WHITE
                } else {
                    BLACK
                };
                t!(chart.draw_series(std::iter::once(Text::new(
                    value,
                    (g as f64 + 0.5, y + 0.5),
                    text(HPos::Center, VPos::Center, &ink),
                ))));
            }
            t!(chart.draw_series(std::iter::once(
                EmptyElement::at((0.0, y + 0.5))
                    + Text::new(
                        label.clone(),
                        (-8, 0),
                        text(HPos::Right, VPos::Center, &BLACK)
                    )
            )));
        }
        // A white gap between vocabularies.
        let group = self.group.max(1);
        t!(
            chart.draw_series((group..self.rows.len()).step_by(group).map(|r| {
                let y = ny - r as f64;
                PathElement::new(vec![(0.0, y), (nx, y)], WHITE.stroke_width(3))
            }))
        );
        // The column labels in their own band above the cells, clear of the title.
        t!(
            chart.draw_series(self.grounds.iter().enumerate().map(|(g, name)| {
                EmptyElement::at((g as f64 + 0.5, ny))
                    + Text::new(
                        name.clone(),
                        (0, -8),
                        text(HPos::Center, VPos::Bottom, &BLACK),
                    )
            }))
        );
        t!(chart.draw_series(std::iter::once(
            EmptyElement::at((0.0, 0.0))
                + Rectangle::new([(0, 12), (22, 28)], NO_VALUE.filled())
                + Text::new("–", (11, 20), text(HPos::Center, VPos::Center, &BLACK))
                + Text::new(
                    "no value: no flat solution to replay on that slope",
                    (30, 20),
                    text(HPos::Left, VPos::Center, &BLACK),
                )
        )));
        colour_bar(
            &bar,
            Self::MARGIN + Self::COLUMN_LABELS_PX,
            Self::MARGIN + Self::NOTE_PX,
        )
    }
}

/// The heat map's colour bar: the share 0–1 it maps, bottom to top, with ticks and a label,
/// its top and bottom at `top` and `bottom` pixels from the strip's edges (the cells').
fn colour_bar<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    top: u32,
    bottom: u32,
) -> DrawResult {
    const STEPS: usize = 100;
    let mut bar = t!(ChartBuilder::on(strip)
        .margin_top(top)
        .margin_bottom(bottom)
        .margin_left(28)
        .margin_right(8)
        .set_label_area_size(LabelAreaPosition::Right, 62)
        .build_cartesian_2d(0.0..1.0, 0.0..1.0));
    let tick = |s: &f64| format!("{s:.1}");
    t!(bar
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(6)
        .y_label_formatter(&tick)
        .y_desc("share that succeeds")
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 13))
        .draw());
    t!(bar.draw_series((0..STEPS).map(|k| {
        let (lo, hi) = (k as f64 / STEPS as f64, (k + 1) as f64 / STEPS as f64);
        Rectangle::new(
            [(0.0, lo), (1.0, hi)],
            heat_colour((lo + hi) / 2.0).filled(),
        )
    })));
    t!(bar.draw_series(std::iter::once(Rectangle::new(
        [(0.0, 0.0), (1.0, 1.0)],
        BLACK.stroke_width(1)
    ))));
    Ok(())
}

#[cfg(test)]
mod tests {
    use plotters::style::FontDesc;

    use super::*;

    /// Draws `plot` into memory: (RGB bytes, width, height).
    fn render(plot: &impl Plot) -> (Vec<u8>, u32, u32) {
        register_font();
        let (w, h) = plot.size();
        let mut buf = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
            plot.draw(&root).expect("the plot draws");
            root.present().expect("the bitmap is finished");
        }
        (buf, w, h)
    }

    /// Pixels that are not white in the rectangle [x0, x1) × [y0, y1).
    fn ink(buf: &[u8], w: u32, (x0, x1): (u32, u32), (y0, y1): (u32, u32)) -> usize {
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| ((y * w + x) * 3) as usize))
            .filter(|&i| buf[i..i + 3] != [255, 255, 255])
            .count()
    }

    /// The SVG text of `plot`.
    fn svg(plot: &impl Plot) -> String {
        register_font();
        let mut s = String::new();
        {
            let root = SVGBackend::with_string(&mut s, plot.size()).into_drawing_area();
            plot.draw(&root).expect("the plot draws");
            root.present().expect("the SVG is finished");
        }
        s
    }

    fn curves(vocabularies: usize) -> LearningCurves {
        let series = (0..vocabularies)
            .map(|v| {
                let rise = 1.0 + v as f64;
                let pts = (0..=30)
                    .map(|k| {
                        let e = 5.0 * k as f64;
                        let m = (e * rise / 100.0).min(1.0);
                        (e, m, (m - 0.2).max(0.0), (m + 0.1).min(1.0))
                    })
                    .collect();
                (format!("V{}", v + 1), pts)
            })
            .collect();
        LearningCurves {
            head: Head::Original,
            episodes: 150.0,
            seeds: Some(10),
            series,
        }
    }

    fn heat() -> RobustnessHeat {
        let grounds = ["up22", "down22", "left22", "right22", "up30", "down30"];
        let rows = (0..6)
            .map(|r| {
                let shares = (0..grounds.len())
                    .map(|g| (r != 2 || g < 4).then(|| ((r * 7 + g * 3) % 11) as f64 / 10.0))
                    .collect();
                (format!("V{} {}", r / 3 + 1, ["O", "V", "R"][r % 3]), shares)
            })
            .collect();
        RobustnessHeat {
            grounds: grounds.map(String::from).to_vec(),
            group: 3,
            rows,
        }
    }

    fn survival() -> Survival {
        Survival {
            head: Head::Original,
            episodes: 150,
            series: vec![
                ("V1".into(), vec![Some(20), None, Some(60)]),
                ("V2".into(), vec![Some(100), Some(140), None]),
            ],
        }
    }

    fn bars() -> GroupedBars {
        GroupedBars {
            name: "bars",
            caption: "A grouped bar chart",
            x_desc: "vocabulary",
            y_desc: "value",
            counts: true,
            groups: vec!["V1".into(), "V2".into()],
            series: vec![
                ("original".into(), vec![Some(3.0), Some(1.0)]),
                ("round".into(), vec![None, Some(2.0)]),
            ],
        }
    }

    #[test]
    fn the_bundled_font_resolves_by_its_family_alone() {
        register_font();
        // plotters' ab_glyph fonts come only from its registry, never from the system: a
        // family that was never registered does not resolve, the bundled one does.
        assert!(
            FontDesc::new(FontFamily::Name("No Such Family"), 13.0, FontStyle::Normal)
                .box_size("V1")
                .is_err()
        );
        for (text, wider_than) in [("V1", 8), ("training episodes", 90), ("0.25", 20)] {
            let (w, h) = FontDesc::new(FontFamily::Name(FONT), 13.0, FontStyle::Normal)
                .box_size(text)
                .expect("the bundled font lays out text");
            assert!(w > wider_than && h > 5, "{text}: {w}×{h}");
        }
        // Bold (unbundled) falls back to the regular face rather than failing.
        assert!(
            FontDesc::new(FontFamily::Name(FONT), 13.0, FontStyle::Bold)
                .box_size("V1")
                .is_ok()
        );
    }

    /// Every plot draws into memory, with text in its title band (centred, top 30 px) that a
    /// missing font would leave blank.
    #[test]
    fn every_plot_draws_its_title_with_the_bundled_font() {
        let drawn = [
            ("learning", render(&curves(6))),
            ("learning, two panels", render(&curves(2))),
            ("survival", render(&survival())),
            ("bars", render(&bars())),
            ("heat map", render(&heat())),
        ];
        for (name, (buf, w, h)) in drawn {
            assert!(h > 100, "{name}: {h} px high");
            let title = ink(&buf, w, (w / 2 - 100, w / 2 + 100), (0, 30));
            assert!(title > 150, "{name}: {title} dark pixels in the title band");
        }
    }

    #[test]
    fn learning_panels_are_a_grid_of_at_most_three_columns() {
        for (n, grid) in [
            (1, (1, 1)),
            (2, (1, 2)),
            (3, (1, 3)),
            (4, (2, 3)),
            (6, (2, 3)),
            (7, (3, 3)),
        ] {
            assert_eq!(panel_grid(n), grid, "{n} panels");
        }
        assert_eq!(curves(6).size(), (1200, 80 + 2 * LearningCurves::PANEL_PX));
        let s = svg(&curves(6));
        for label in [
            "median over 10 seeds",
            "interquartile range over seeds (25th–75th percentile)",
            "V1",
            "V6",
        ] {
            assert!(s.contains(label), "the learning plot lacks {label}");
        }
        // Whole-number episode ticks; the x axis is named once per column, on the bottom row.
        assert!(s.contains("\n140\n") && !s.contains("140.0"));
        assert_eq!(s.matches("training episodes").count(), 3);
        assert_eq!(s.matches("greedy success share").count(), 2 + 1);
        assert!(s.contains("font-family=\"DejaVu Sans, sans-serif\""));
    }

    #[test]
    fn quartiles_over_seeds_at_each_evaluation() {
        // Four seeds at two evaluations; a third evaluation only one seed reached.
        let per_seed = [
            vec![0.0, 0.25, 1.0],
            vec![0.25, 0.5],
            vec![0.5, 1.0],
            vec![1.0, 1.0],
        ];
        let curve = quartile_curve(&[0, 5, 10], &per_seed);
        // Linear between order statistics: positions 0.75, 1.5, 2.25 of four values.
        assert_eq!(
            curve,
            [
                (0.0, 0.375, 0.1875, 0.625),
                (5.0, 0.75, 0.4375, 1.0),
                (10.0, 1.0, 1.0, 1.0)
            ]
        );
        assert!(quartile_curve(&[0, 5], &[]).is_empty());
    }

    #[test]
    fn heat_map_labels_clear_of_the_title_and_a_colour_bar() {
        let plot = heat();
        let (buf, w, h) = render(&plot);
        // Between the title (ends about 30 px down) and the column labels' band: a blank line.
        let cells_top = 30 + RobustnessHeat::MARGIN + RobustnessHeat::COLUMN_LABELS_PX;
        let blank_rows = (20..cells_top)
            .filter(|&y| ink(&buf, w, (0, w - RobustnessHeat::BAR_STRIP_PX), (y, y + 1)) == 0)
            .count();
        assert!(
            blank_rows >= 3,
            "{blank_rows} blank pixel rows above the column labels"
        );
        // The bar's gradient: dark blue at the top, near white at the bottom.
        let x = w - RobustnessHeat::BAR_STRIP_PX + 40;
        let px = |y: u32| {
            let i = ((y * w + x) * 3) as usize;
            [buf[i], buf[i + 1], buf[i + 2]]
        };
        let (top, bottom) = (
            px(cells_top + 10),
            px(h - RobustnessHeat::MARGIN - RobustnessHeat::NOTE_PX - 4),
        );
        assert!(top[0] < 60 && top[2] > 120, "top of the bar: {top:?}");
        assert!(bottom[0] > 230, "bottom of the bar: {bottom:?}");
        let s = svg(&plot);
        for label in [
            "share that succeeds",
            "\n0.0\n",
            "\n1.0\n",
            "\nup22\n",
            "no flat solution to replay",
        ] {
            assert!(s.contains(label), "the heat map lacks {label}");
        }
    }

    #[test]
    fn episode_ticks_are_whole_numbers() {
        assert_eq!(whole_tick(20.0), "20");
        assert_eq!(whole_tick(0.0), "0");
        assert_eq!(whole_tick(147.6), "148");
        assert_eq!(whole_tick(14.0), "14");
    }

    #[test]
    fn survival_steps_rise_at_each_seed() {
        // Seeds at 10 and 30 episodes, one never: 0 until 10, 1/3 until 30, then 2/3.
        let pts = Survival::steps(&[Some(30), None, Some(10)], 50);
        let third = 1.0 / 3.0;
        assert_eq!(
            pts,
            [
                (0.0, 0.0),
                (10.0, 0.0),
                (10.0, third),
                (30.0, third),
                (30.0, 2.0 * third),
                (50.0, 2.0 * third)
            ]
        );
    }
}
