//! The report's plots (plotters), each as SVG and PNG: learning curves and seeds at full
//! success per head, BDI per vocabulary and head, a robustness heat map over the grounds,
//! knockdown class histograms.
//! Text needs a TrueType font: DejaVu Sans from the system (or `MINIDOG_FONT`); without one
//! the report says that the plots were skipped.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;

use super::table2::head_letter;
use super::{GridResults, ReportDocument, ReportError};
use crate::robot::{Head, Posture};

pub(crate) const FONT: &str = "sans-serif";
const FONT_PATHS: [&str; 4] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
];

/// Registers a font once; the error says where we looked.
pub(crate) fn font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let mut candidates: Vec<String> = std::env::var("MINIDOG_FONT").into_iter().collect();
            candidates.extend(FONT_PATHS.iter().map(|s| s.to_string()));
            let bytes = candidates
                .iter()
                .find_map(|p| std::fs::read(p).ok())
                .ok_or_else(|| {
                    format!(
                        "no TrueType font found (looked at {}; set MINIDOG_FONT to a .ttf file)",
                        candidates.join(", ")
                    )
                })?;
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            plotters::style::register_font(FONT, FontStyle::Normal, bytes)
                .map_err(|_| "the font file does not parse".to_owned())
        })
        .clone()
}

/// Six distinguishable colours, one per vocabulary (Okabe–Ito).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(230, 159, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(213, 94, 0),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

pub(crate) fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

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

pub(crate) fn write_plot(
    dir: &Path,
    plot: &impl Plot,
    written: &mut Vec<String>,
) -> Result<(), ReportError> {
    let name = plot.name();
    let err = |path: &Path, message: String| ReportError::Plot {
        path: path.to_owned(),
        message,
    };
    let svg = dir.join(format!("{name}.svg"));
    {
        let root = SVGBackend::new(&svg, plot.size()).into_drawing_area();
        plot.draw(&root).map_err(|m| err(&svg, m))?;
        root.present().map_err(|e| err(&svg, e.to_string()))?;
    }
    let png = dir.join(format!("{name}.png"));
    {
        let root = BitMapBackend::new(&png, plot.size()).into_drawing_area();
        plot.draw(&root).map_err(|m| err(&png, m))?;
        root.present().map_err(|e| err(&png, e.to_string()))?;
    }
    written.push(format!("{name}.svg"));
    written.push(format!("{name}.png"));
    Ok(())
}

/// Writes every plot into `dir`; returns the file names.
/// Before writing plots into `dir`: a font (else the error the caller reports as "plots
/// skipped") and the folder.
pub(crate) fn prepare_dir(dir: &Path) -> Result<(), ReportError> {
    font().map_err(|m| ReportError::Plot {
        path: dir.to_owned(),
        message: m,
    })?;
    std::fs::create_dir_all(dir).map_err(|e| ReportError::Write {
        path: dir.to_owned(),
        source: e,
    })
}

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

type EpisodesChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// A white chart of a share (0–1) against training episodes, its mesh drawn.
fn episodes_chart<'a, DB: DrawingBackend>(
    root: &'a DrawingArea<DB, Shift>,
    caption: String,
    episodes: f64,
    y_desc: &str,
) -> Result<EpisodesChart<'a, DB>, String> {
    t!(root.fill(&WHITE));
    let mut chart = t!(ChartBuilder::on(root)
        .caption(caption, (FONT, 17))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..episodes, 0.0..1.05));
    t!(chart
        .configure_mesh()
        .x_desc("training episodes")
        .x_label_formatter(&|e| episode_tick(*e))
        .y_desc(y_desc)
        .label_style((FONT, 13))
        .draw());
    Ok(chart)
}

/// An episode axis tick: episodes are counted, so "20", not "20.0".
fn episode_tick(episodes: f64) -> String {
    format!("{episodes:.0}")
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

/// (episode, mean, min, max) of the greedy success share.
type CurvePoint = (f64, f64, f64, f64);

/// Greedy success over training episodes, mean over seeds with a min–max band.
struct LearningCurves {
    head: Head,
    episodes: f64,
    /// (vocabulary, points (episode, mean, min, max)).
    series: Vec<(String, Vec<CurvePoint>)>,
}

impl LearningCurves {
    fn new(results: &GridResults, head: Head) -> LearningCurves {
        let mut series = Vec::new();
        let mut episodes: f64 = 1.0;
        for v in &results.vocabularies {
            let Some(l) = results.flat_cell(v, head).and_then(|c| c.learning.as_ref()) else {
                continue;
            };
            episodes = episodes.max(l.episodes as f64);
            let pts = l
                .eval_episodes
                .iter()
                .enumerate()
                .map(|(k, &e)| (e as f64, l.eval_curve[k], l.eval_min[k], l.eval_max[k]))
                .collect();
            series.push((v.clone(), pts));
        }
        LearningCurves {
            head,
            episodes,
            series,
        }
    }
}

impl Plot for LearningCurves {
    fn name(&self) -> String {
        format!("learning_{}", self.head)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let mut chart = episodes_chart(
            root,
            format!(
                "Learning progress, {} head: greedy success over initial positions (mean over \
                 seeds, band min–max)",
                self.head
            ),
            self.episodes,
            "greedy success share",
        )?;
        for (i, (v, pts)) in self.series.iter().enumerate() {
            let c = colour(i);
            let mut band: Vec<(f64, f64)> = pts.iter().map(|p| (p.0, p.3)).collect();
            band.extend(pts.iter().rev().map(|p| (p.0, p.2)));
            t!(chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.12).filled()))));
            t!(chart.draw_series(LineSeries::new(
                pts.iter().map(|p| (p.0, p.1)),
                c.stroke_width(2)
            )))
            .label(v.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
        framed_legend(&mut chart, SeriesLabelPosition::LowerRight)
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
        let mut chart = episodes_chart(
            root,
            format!(
                "Learning seeds at full greedy success, {} head (share of seeds whose greedy \
                 policy solves every initial position)",
                self.head
            ),
            self.episodes as f64,
            "share of seeds at 100%",
        )?;
        for (i, (v, seeds)) in self.series.iter().enumerate() {
            let c = colour(i);
            t!(chart.draw_series(LineSeries::new(
                Survival::steps(seeds, self.episodes),
                c.stroke_width(2)
            )))
            .label(v.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
        framed_legend(&mut chart, SeriesLabelPosition::LowerRight)
    }
}

/// Bars in groups: one group per x label, one bar per series in each group.
struct GroupedBars {
    name: &'static str,
    caption: &'static str,
    y_desc: &'static str,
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
        y_desc: "BDI",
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
        caption: "Knockdowns per head (learner's start bank, flat: toppled and settled trials \
                  only, Upright not shown)",
        y_desc: "knockdowns",
        groups: Posture::FALLEN.iter().map(|p| p.to_string()).collect(),
        series,
    }
}

impl Plot for GroupedBars {
    fn name(&self) -> String {
        self.name.into()
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        use plotters::style::text_anchor::{HPos, Pos, VPos};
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
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..n, 0.0..top));
        t!(chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_desc(self.y_desc)
            .label_style((FONT, 13))
            .draw());
        let width = 0.8 / self.series.len().max(1) as f64;
        for (j, (label, values)) in self.series.iter().enumerate() {
            let c = colour(j);
            let bars = values.iter().enumerate().filter_map(|(i, v)| {
                let x0 = i as f64 + 0.1 + j as f64 * width;
                v.map(|v| Rectangle::new([(x0, 0.0), (x0 + width * 0.95, v)], c.filled()))
            });
            t!(chart.draw_series(bars))
                .label(label.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], c.filled()));
        }
        for (i, g) in self.groups.iter().enumerate() {
            t!(chart.draw_series(std::iter::once(Text::new(
                g.clone(),
                (i as f64 + 0.5, -top * 0.02),
                (FONT, 14)
                    .into_font()
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Center, VPos::Top)),
            ))));
        }
        framed_legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        Ok(())
    }
}

/// Robustness share per (vocabulary, head) and slope ground.
struct RobustnessHeat {
    grounds: Vec<String>,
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
                rows.push((format!("{v} {}", head_letter(h)), shares));
            }
        }
        RobustnessHeat {
            grounds: grounds.iter().map(|g| g.name()).collect(),
            rows,
        }
    }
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
        (900, 120 + 28 * self.rows.len() as u32)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        use plotters::style::text_anchor::{HPos, Pos, VPos};
        t!(root.fill(&WHITE));
        let (nx, ny) = (self.grounds.len() as f64, self.rows.len() as f64);
        let mut chart = t!(ChartBuilder::on(root)
            .caption(
                "Robustness: share of flat solutions that still succeed, per slope ground",
                (FONT, 17),
            )
            .margin(12)
            .x_label_area_size(10)
            .y_label_area_size(10)
            .margin_left(80)
            .margin_top(40)
            .build_cartesian_2d(0.0..nx, 0.0..ny));
        let centre = |h| {
            (FONT, 12)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(h, VPos::Center))
        };
        for (r, (label, shares)) in self.rows.iter().enumerate() {
            let y = ny - r as f64 - 1.0;
            for (g, share) in shares.iter().enumerate() {
                let fill = share.map_or(RGBColor(220, 220, 220), heat_colour);
                t!(chart.draw_series(std::iter::once(Rectangle::new(
                    [(g as f64, y), (g as f64 + 1.0, y + 1.0)],
                    fill.filled()
                ))));
                let text = share.map_or("–".into(), |s| format!("{s:.2}"));
                let ink = if share.unwrap_or(0.0) > 0.55 {
                    WHITE
                } else {
                    BLACK
                };
                t!(chart.draw_series(std::iter::once(Text::new(
                    text,
                    (g as f64 + 0.5, y + 0.5),
                    (FONT, 12)
                        .into_font()
                        .color(&ink)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))));
            }
            t!(chart.draw_series(std::iter::once(Text::new(
                label.clone(),
                (-0.08, y + 0.5),
                centre(HPos::Right),
            ))));
        }
        for (g, name) in self.grounds.iter().enumerate() {
            t!(chart.draw_series(std::iter::once(Text::new(
                name.clone(),
                (g as f64 + 0.5, ny + 0.35),
                centre(HPos::Center),
            ))));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn episode_ticks_are_whole_numbers() {
        assert_eq!(episode_tick(20.0), "20");
        assert_eq!(episode_tick(0.0), "0");
        assert_eq!(episode_tick(147.6), "148");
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
