//! The ensemble report's plots (docs/ensemble.md §4), each as SVG and PNG, drawn with the
//! machinery of [`crate::report::plots`] (its bundled font, palette and `write_plot`): the null
//! distribution of Table 2 agreement against the permutation baseline, BDI against LP and Flx
//! against BDI per head, and the design rules as a forest plot. Every plot is a function of
//! ensemble.json alone, so the same document gives the same bytes.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::null::{Histogram, NullDistribution, PermutationBaseline, REPRODUCES};
use super::power::AtK;
use super::rules::RuleResult;
use super::units::VocabularyRow;
use super::{EnsembleData, EnsembleDocument};
use crate::report::ReportError;
use crate::report::plots::{FONT, Plot, colour, framed_legend, write_plot};
use crate::report::table2::head_letter;
use crate::robot::Head;

macro_rules! t {
    ($e:expr) => {
        $e.map_err(|e| e.to_string())?
    };
}

/// A pixel position.
type BackendCoord = (i32, i32);

const GREY: RGBColor = RGBColor(128, 128, 128);
const LIGHT: RGBColor = RGBColor(244, 244, 244);

/// Writes the ensemble plots into `dir`; returns the file names written (relative to `dir`).
/// Text is drawn with the bundled font of [`crate::report::plots`], so only a failed write errors.
pub fn write_all(
    _data: &EnsembleData,
    doc: &EnsembleDocument,
    dir: &Path,
) -> Result<Vec<String>, ReportError> {
    write_parts(
        &Parts {
            rows: &doc.vocabularies,
            null: &doc.null_distribution,
            baseline: &doc.permutation_baseline,
            rules: &doc.rules,
            by_k: &doc.by_k,
        },
        dir,
    )
}

/// What the plots read of the document.
struct Parts<'a> {
    rows: &'a [VocabularyRow],
    null: &'a NullDistribution,
    baseline: &'a PermutationBaseline,
    rules: &'a [RuleResult],
    by_k: &'a [AtK],
}

fn write_parts(parts: &Parts, dir: &Path) -> Result<Vec<String>, ReportError> {
    crate::report::plots::prepare_dir(dir)?;
    let mut written = Vec::new();
    let null = NullRho {
        null: parts.null,
        baseline: parts.baseline,
    };
    write_plot(dir, &null, &mut written)?;
    write_plot(dir, &Scatter::bdi_lp(parts.rows), &mut written)?;
    write_plot(dir, &Scatter::flx_bdi(parts.rows), &mut written)?;
    write_plot(dir, &Forest { rules: parts.rules }, &mut written)?;
    write_plot(
        dir,
        &ByK {
            rows: parts.by_k,
            rules: parts.rules,
        },
        &mut written,
    )?;
    Ok(written)
}

/// A histogram's counts as shares of its total; `None` when it is empty.
fn shares(h: &Histogram) -> Option<Vec<f64>> {
    let total: u64 = h.counts.iter().sum();
    (total > 0).then(|| h.counts.iter().map(|&c| c as f64 / total as f64).collect())
}

/// `[lo, hi)` of bin `i`.
fn bin(h: &Histogram, i: usize) -> (f64, f64) {
    (h.lo + h.width * i as f64, h.lo + h.width * (i + 1) as f64)
}

/// A padded axis range over the finite values (with 0 in it when `zero`); (0, 1) without any.
fn span(values: impl IntoIterator<Item = f64>, zero: bool) -> (f64, f64) {
    let (mut lo, mut hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo > hi {
        return (0.0, 1.0);
    }
    if zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if hi - lo < 1e-9 {
        lo -= 0.5;
        hi += 0.5;
    }
    let pad = (hi - lo) * 0.06;
    (lo - pad, hi + pad)
}

/// V1–V6 in every ensemble plot: vermillion, apart from the sampled vocabularies' blue.
const PAPER_COLOUR: RGBColor = RGBColor(213, 94, 0);

/// `n` with thousands separators: 1,000,000.
fn thousands(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

fn legend_line(c: RGBColor) -> impl Fn(BackendCoord) -> PathElement<BackendCoord> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2))
}

fn legend_dot(c: RGBColor) -> impl Fn(BackendCoord) -> Circle<BackendCoord, i32> {
    move |(x, y)| Circle::new((x + 9, y), 5, c.filled())
}

/// Mean ρ over the consistent six-sets, as shares, against the permutation baseline.
struct NullRho<'a> {
    null: &'a NullDistribution,
    baseline: &'a PermutationBaseline,
}

impl Plot for NullRho<'_> {
    fn name(&self) -> String {
        "ensemble_null_rho".into()
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        t!(root.fill(&WHITE));
        let (n, p) = (self.null, self.baseline);
        let null = shares(&n.histogram);
        let perm = shares(&p.histogram);
        let top = null
            .iter()
            .chain(&perm)
            .flatten()
            .fold(0.0, |a: f64, b| a.max(*b));
        // Headroom: the legend sits above the bars and the lines end below it.
        let data_top = if top > 0.0 { top } else { 0.0625 };
        let top = data_top * 1.6;
        let caption = if n.consistent_sets == 0 {
            "Table 2 agreement: no consistent six-set; the permutation baseline alone".to_owned()
        } else if null.is_none() {
            format!(
                "Table 2 agreement: no ρ defined in any of the {} consistent six-sets; \
                 the permutation baseline alone",
                thousands(n.consistent_sets)
            )
        } else {
            format!(
                "Table 2 agreement: mean ρ over {} consistent six-sets ({}) against random ranks",
                thousands(n.sets.saturating_sub(n.undefined)),
                n.method
            )
        };
        let mut chart = t!(ChartBuilder::on(root)
            .caption(caption, (FONT, 17))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-1.0..1.0, 0.0..top));
        t!(chart
            .configure_mesh()
            .x_desc("mean Spearman ρ with the paper over Table 2's nine emergent columns")
            .y_desc("share of sets (bins of 0.05)")
            .label_style((FONT, 13))
            .draw());
        if let Some(null) = &null {
            let c = colour(0).mix(0.45);
            let bars = null
                .iter()
                .enumerate()
                .filter(|(_, s)| **s > 0.0)
                .map(|(i, s)| {
                    let (x0, x1) = bin(&n.histogram, i);
                    Rectangle::new([(x0, 0.0), (x1, *s)], c.filled())
                });
            t!(chart.draw_series(bars))
                .label(format!(
                    "consistent six-sets playing V1–V6 ({}, {})",
                    thousands(n.sets.saturating_sub(n.undefined)),
                    n.method
                ))
                .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 18, y + 5)], c.filled()));
        }
        if let Some(perm) = &perm {
            let h = &p.histogram;
            let mut outline = vec![(bin(h, 0).0, 0.0)];
            for (i, s) in perm.iter().enumerate() {
                let (x0, x1) = bin(h, i);
                outline.push((x0, *s));
                outline.push((x1, *s));
            }
            outline.push((bin(h, perm.len() - 1).1, 0.0));
            t!(chart.draw_series(LineSeries::new(outline, BLACK.stroke_width(2))))
                .label(format!(
                    "permutation baseline: random ranks ({} draws)",
                    thousands(p.draws)
                ))
                .legend(legend_line(BLACK));
        }
        let vertical = |x: f64| vec![(x, 0.0), (x, data_top * 1.1)];
        t!(chart.draw_series(DashedLineSeries::new(
            vertical(REPRODUCES),
            6,
            4,
            GREY.stroke_width(2)
        )))
        .label(format!(
            "{REPRODUCES}: \"reproduces Table 2\" (pre-registered)"
        ))
        .legend(legend_line(GREY));
        if let Some(best) = n.mean_rho.max.filter(|m| m.is_finite()) {
            let c = colour(2);
            let names = if n.best_set.is_empty() {
                String::new()
            } else {
                format!(": {}", n.best_set.join(", "))
            };
            t!(chart.draw_series(LineSeries::new(vertical(best), c.stroke_width(2))))
                .label(format!("best set, mean ρ = {best:.3}{names}"))
                .legend(legend_line(c));
        }
        if let Some(ours) = n.ours_mean_rho.filter(|m| m.is_finite()) {
            let c = PAPER_COLOUR;
            t!(chart.draw_series(LineSeries::new(vertical(ours), c.stroke_width(2))))
                .label(format!("our V1–V6, mean ρ = {ours:.3}"))
                .legend(legend_line(c));
        }
        framed_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    }
}

/// A value of a row: `values[column_head]`, finite.
fn value(row: &VocabularyRow, column: &str, head: Head) -> Option<f64> {
    let key = format!("{column}_{}", head_letter(head));
    row.values
        .get(&key)
        .copied()
        .flatten()
        .filter(|v| v.is_finite())
}

type Axis = fn(&VocabularyRow, Head) -> Option<f64>;

/// One panel per head: every vocabulary as a point, V1–V6 in their own colour and labelled.
struct Scatter<'a> {
    name: &'static str,
    caption: &'static str,
    x_desc: &'static str,
    y_desc: &'static str,
    x: Axis,
    y: Axis,
    /// Which points are censored (drawn open), where the y value can be.
    censored: Option<fn(&VocabularyRow, Head) -> bool>,
    rows: &'a [VocabularyRow],
}

impl<'a> Scatter<'a> {
    fn bdi_lp(rows: &'a [VocabularyRow]) -> Scatter<'a> {
        Scatter {
            name: "ensemble_bdi_lp",
            caption: "BDI against learning progress per head (flat ground)",
            x_desc: "BDI",
            y_desc: "LP: mean episodes to full success (lower is better)",
            x: |r, h| value(r, "BDI", h),
            y: |r, h| value(r, "LP", h),
            censored: Some(|r, h| {
                r.heads
                    .get(head_letter(h))
                    .is_some_and(|x| x.seeds_full_success < x.seeds)
            }),
            rows,
        }
    }

    fn flx_bdi(rows: &'a [VocabularyRow]) -> Scatter<'a> {
        Scatter {
            name: "ensemble_flx_bdi",
            caption: "Flx against BDI per head (flat ground)",
            x_desc: "Flx of the vocabulary",
            y_desc: "BDI",
            x: |r, _| Some(r.flx).filter(|v| v.is_finite()),
            y: |r, h| value(r, "BDI", h),
            censored: None,
            rows,
        }
    }
}

/// Label offsets (pixels from the point, the text's left bottom) tried in turn, so that no two
/// V1–V6 labels overlap each other or a V1–V6 point.
const LABEL_OFFSETS: [(i32, i32); 8] = [
    (7, -6),
    (7, 18),
    (-30, -6),
    (-30, 18),
    (7, -20),
    (-30, -20),
    (7, 32),
    (-30, 32),
];
const LABEL_BOX: (i32, i32) = (24, 13);

/// Where each labelled point's label goes: the first offset whose box is clear of the boxes
/// already placed and of every labelled point.
fn place_labels(points: &[(i32, i32)]) -> Vec<(i32, i32)> {
    let overlaps = |a: (i32, i32, i32, i32), b: (i32, i32, i32, i32)| {
        a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
    };
    let label_box = |(px, py): (i32, i32), (dx, dy): (i32, i32)| {
        (
            px + dx,
            py + dy - LABEL_BOX.1,
            px + dx + LABEL_BOX.0,
            py + dy,
        )
    };
    let dots: Vec<(i32, i32, i32, i32)> = points
        .iter()
        .map(|&(x, y)| (x - 5, y - 5, x + 5, y + 5))
        .collect();
    let mut placed: Vec<(i32, i32, i32, i32)> = Vec::new();
    points
        .iter()
        .map(|&p| {
            let offset = LABEL_OFFSETS
                .iter()
                .copied()
                .find(|&o| {
                    let b = label_box(p, o);
                    !placed.iter().chain(&dots).any(|&q| overlaps(b, q))
                })
                .unwrap_or(LABEL_OFFSETS[0]);
            placed.push(label_box(p, offset));
            offset
        })
        .collect()
}

impl Plot for Scatter<'_> {
    fn name(&self) -> String {
        self.name.into()
    }
    fn size(&self) -> (u32, u32) {
        (1350, 500)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        t!(root.fill(&WHITE));
        let area = t!(root.titled(self.caption, (FONT, 17)));
        let (strip, body) = area.split_vertically(34);
        let (sampled_colour, paper_colour) = (colour(0).mix(0.55), PAPER_COLOUR);
        let sampled = self.rows.iter().filter(|r| r.sampled).count();
        let mut legend = vec![
            (
                format!("sampled vocabularies ({sampled})"),
                sampled_colour.filled(),
                3,
            ),
            (
                "V1–V6 (the paper's vocabularies)".to_owned(),
                paper_colour.filled(),
                5,
            ),
        ];
        if self.censored.is_some() {
            legend.push((
                "open: some seeds never reached full success (counted as episodes + 1)".to_owned(),
                BLACK.stroke_width(1),
                4,
            ));
        }
        legend_strip(&strip, &legend)?;
        // One y scale for the three panels, so that heads compare at a glance.
        let all_y = Head::ALL
            .iter()
            .flat_map(|&h| self.rows.iter().filter_map(move |r| (self.y)(r, h)));
        let (y0, y1) = span(all_y, true);
        for (panel, head) in body.split_evenly((1, 3)).iter().zip(Head::ALL) {
            self.panel(panel, head, (y0, y1), (sampled_colour, paper_colour))?;
        }
        Ok(())
    }
}

impl Scatter<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        panel: &DrawingArea<DB, Shift>,
        head: Head,
        (y0, y1): (f64, f64),
        (sampled_colour, paper_colour): (RGBAColor, RGBColor),
    ) -> Result<(), String> {
        let points: Vec<(f64, f64, &VocabularyRow, bool)> = self
            .rows
            .iter()
            .filter_map(|r| {
                let censored = self.censored.is_some_and(|c| c(r, head));
                Some(((self.x)(r, head)?, (self.y)(r, head)?, r, censored))
            })
            .collect();
        let (x0, x1) = span(points.iter().map(|p| p.0), true);
        let mut chart = t!(ChartBuilder::on(panel)
            .caption(format!("{head} head ({})", head_letter(head)), (FONT, 15))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(x0..x1, y0..y1));
        t!(chart
            .configure_mesh()
            .x_desc(self.x_desc)
            .y_desc(self.y_desc)
            .label_style((FONT, 12))
            .draw());
        if points.is_empty() {
            t!(chart.draw_series(std::iter::once(Text::new(
                "no vocabulary with values for this head",
                ((x0 + x1) / 2.0, (y0 + y1) / 2.0),
                (FONT, 13)
                    .into_font()
                    .color(&GREY)
                    .pos(Pos::new(HPos::Center, VPos::Center)),
            ))));
        }
        let style = |censored: bool, c: RGBAColor| {
            if censored {
                c.stroke_width(1)
            } else {
                c.filled()
            }
        };
        t!(
            chart.draw_series(points.iter().filter(|p| p.2.sampled).map(|p| Circle::new(
                (p.0, p.1),
                3,
                style(p.3, sampled_colour)
            )))
        );
        // V1–V6 over the sampled points, their labels placed clear of each other.
        let paper: Vec<&(f64, f64, &VocabularyRow, bool)> =
            points.iter().filter(|p| !p.2.sampled).collect();
        let pixels: Vec<(i32, i32)> = paper
            .iter()
            .map(|p| chart.backend_coord(&(p.0, p.1)))
            .collect();
        let offsets = place_labels(&pixels);
        let ink = paper_colour.to_rgba();
        t!(
            chart.draw_series(paper.iter().zip(offsets).map(|(p, offset)| {
                EmptyElement::at((p.0, p.1))
                    + Circle::new((0, 0), 5, style(p.3, ink).stroke_width(2))
                    + Text::new(
                        p.2.name.clone(),
                        offset,
                        (FONT, 12)
                            .into_font()
                            .color(&paper_colour)
                            .pos(Pos::new(HPos::Left, VPos::Bottom)),
                    )
            }))
        );
        Ok(())
    }
}

/// A legend in a strip of its own, centred, so that it hides no point: (label, marker style,
/// marker radius) left to right.
fn legend_strip<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    items: &[(String, ShapeStyle, i32)],
) -> Result<(), String> {
    const MARKER: i32 = 16;
    const GAP: i32 = 36;
    let style = (FONT, 13)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let mut widths = Vec::with_capacity(items.len());
    for (label, _, _) in items {
        widths.push(t!(strip.estimate_text_size(label, &style)).0 as i32);
    }
    let total =
        widths.iter().map(|w| MARKER + w).sum::<i32>() + GAP * (items.len() as i32 - 1).max(0);
    let (w, h) = strip.dim_in_pixel();
    let (mut x, y) = ((w as i32 - total).max(0) / 2, h as i32 / 2);
    for ((label, marker, r), tw) in items.iter().zip(widths) {
        t!(strip.draw(&Circle::new((x + 5, y), *r, *marker)));
        t!(strip.draw(&Text::new(label.clone(), (x + MARKER, y), style.clone())));
        x += MARKER + tw + GAP;
    }
    Ok(())
}

/// The verdicts, in legend order, with their colours; any other verdict is drawn as the last.
const VERDICTS: [(&str, RGBColor); 3] = [
    ("supported", RGBColor(0, 158, 115)),
    ("contradicted", RGBColor(213, 94, 0)),
    ("inconclusive", GREY),
];

fn verdict_index(verdict: &str) -> usize {
    VERDICTS
        .iter()
        .position(|(v, _)| *v == verdict)
        .unwrap_or(VERDICTS.len() - 1)
}

/// An oriented interval, lo ≤ hi.
type Interval = (f64, f64);

/// A rule's estimate and interval oriented and in units of its minimum effect:
/// direction · (x − θ0) / min_effect; `None` where undefined.
fn oriented(rule: &RuleResult) -> (Option<f64>, Option<Interval>) {
    if !(rule.min_effect.is_finite() && rule.min_effect > 0.0) {
        return (None, None);
    }
    let f = |x: f64| f64::from(rule.direction) * (x - rule.theta0) / rule.min_effect;
    let estimate = rule.estimate.map(f).filter(|e| e.is_finite());
    let interval = rule
        .interval
        .map(|[lo, hi]| {
            let (a, b) = (f(lo), f(hi));
            (a.min(b), a.max(b))
        })
        .filter(|(a, b)| a.is_finite() && b.is_finite());
    (estimate, interval)
}

/// One row per design rule: the oriented effect in units of the minimum effect.
struct Forest<'a> {
    rules: &'a [RuleResult],
}

const ROW_PX: u32 = 30;

impl Plot for Forest<'_> {
    fn name(&self) -> String {
        "ensemble_rules_forest".into()
    }
    fn size(&self) -> (u32, u32) {
        let rows = self.rules.len().max(1) as u32;
        (1300, 150 + ROW_PX * rows)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        t!(root.fill(&WHITE));
        let effects: Vec<_> = self.rules.iter().map(oriented).collect();
        let n = self.rules.len() as f64;
        let (x0, x1) = span(
            effects
                .iter()
                .flat_map(|(e, i)| {
                    e.iter()
                        .copied()
                        .chain(i.iter().flat_map(|(a, b)| [*a, *b]))
                })
                .chain([-0.5, 1.5]),
            true,
        );
        let y_top = n.max(1.0);
        let area = t!(root.titled(
            "The paper's design rules: oriented effect in units of the minimum effect \
             (bootstrap interval)",
            (FONT, 16),
        ));
        // The legend in a strip of its own above the rows, so that it hides none.
        let (strip, body) = area.split_vertically(30);
        let mut legend: Vec<(String, ShapeStyle, i32)> = VERDICTS
            .iter()
            .enumerate()
            .map(|(v, (verdict, c))| {
                let count = self
                    .rules
                    .iter()
                    .filter(|r| verdict_index(r.verdict) == v)
                    .count();
                (format!("{verdict} ({count})"), c.filled(), 5)
            })
            .collect();
        legend.push((
            "dashed line at 1: the minimum effect a design rule needs".to_owned(),
            GREY.filled(),
            2,
        ));
        legend_strip(&strip, &legend)?;
        let mut chart = t!(ChartBuilder::on(&body)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(560)
            .build_cartesian_2d(x0..x1, 0.0..y_top));
        t!(chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_desc("direction · (estimate − θ0) / minimum effect   (> 0: the paper's way; ≥ 1: large enough)")
            .label_style((FONT, 13))
            .draw());
        // Row i (in the document's order, top to bottom) is centred at y = n − i − 0.5.
        let y_of = |i: usize| n - i as f64 - 0.5;
        t!(
            chart.draw_series((0..self.rules.len()).filter(|i| i % 2 == 0).map(|i| {
                let y = y_of(i);
                Rectangle::new([(x0, y - 0.5), (x1, y + 0.5)], LIGHT.filled())
            }))
        );
        t!(chart.draw_series(LineSeries::new(
            vec![(0.0, 0.0), (0.0, n)],
            BLACK.stroke_width(1)
        )));
        t!(chart.draw_series(DashedLineSeries::new(
            vec![(1.0, 0.0), (1.0, n)],
            6,
            4,
            GREY.stroke_width(2)
        )))
        .label("1: the minimum effect a design rule needs")
        .legend(legend_line(GREY));
        let label_font = |h: HPos, c: &RGBColor| {
            (FONT, 13)
                .into_font()
                .color(c)
                .pos(Pos::new(h, VPos::Center))
        };
        t!(
            chart.draw_series(self.rules.iter().enumerate().map(|(i, r)| {
                EmptyElement::at((x0, y_of(i)))
                    + Text::new(r.claim, (-8, 0), label_font(HPos::Right, &BLACK))
            }))
        );
        t!(chart.draw_series(
            effects
                .iter()
                .enumerate()
                .filter(|(_, (e, _))| e.is_none())
                .map(|(i, _)| {
                    EmptyElement::at((x0, y_of(i)))
                        + Text::new("no estimate", (8, 0), label_font(HPos::Left, &GREY))
                })
        ));
        for (v, (verdict, c)) in VERDICTS.iter().enumerate() {
            let c = *c;
            let of_verdict = |i: &usize| verdict_index(self.rules[*i].verdict) == v;
            let count = (0..self.rules.len()).filter(of_verdict).count();
            let mine: Vec<(usize, f64, Option<Interval>)> = effects
                .iter()
                .enumerate()
                .filter(|(i, _)| of_verdict(i))
                .filter_map(|(i, (e, iv))| Some((i, (*e)?, *iv)))
                .collect();
            t!(chart.draw_series(mine.iter().filter_map(|(i, _, iv)| {
                let (lo, hi) = (*iv)?;
                let y = y_of(*i);
                Some(PathElement::new(vec![(lo, y), (hi, y)], c.stroke_width(2)))
            })));
            t!(chart.draw_series(mine.iter().map(|(i, e, _)| Circle::new(
                (*e, y_of(*i)),
                5,
                c.filled()
            ))))
            .label(format!("{verdict} ({count})"))
            .legend(legend_dot(c));
        }
        if self.rules.is_empty() {
            t!(chart.draw_series(std::iter::once(Text::new(
                "no rules",
                ((x0 + x1) / 2.0, 0.5),
                label_font(HPos::Center, &GREY),
            ))));
        }
        Ok(())
    }
}

/// The verdicts as K grows: the null distribution's median and maximum mean ρ against k
/// (top), and every verdict at every k as a coloured cell (bottom).
struct ByK<'a> {
    rows: &'a [AtK],
    rules: &'a [RuleResult],
}

/// Table 2's verdicts, coloured as the rules' (typical: the paper reproduced).
fn table2_colour(verdict: &str) -> RGBColor {
    match verdict {
        "typical" => VERDICTS[0].1,
        "unreachable" => VERDICTS[1].1,
        "lucky" => RGBColor(230, 159, 0),
        _ => LIGHT,
    }
}

impl Plot for ByK<'_> {
    fn name(&self) -> String {
        "ensemble_by_k".into()
    }
    fn size(&self) -> (u32, u32) {
        (1000, 420 + 26 * (self.rules.len() as u32 + 1))
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        t!(root.fill(&WHITE));
        let (top, bottom) = root.split_vertically(340);
        let ks: Vec<f64> = self.rows.iter().map(|r| r.k as f64).collect();
        let (k0, k1) = match (ks.first(), ks.last()) {
            (Some(a), Some(b)) if b > a => (a - 10.0, b + 10.0),
            (Some(a), _) => (a - 10.0, a + 10.0),
            _ => (0.0, 1.0),
        };
        let mut chart = t!(ChartBuilder::on(&top)
            .caption(
                "Table 2 agreement as K grows: mean ρ over the consistent six-sets",
                (FONT, 17),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(230)
            .build_cartesian_2d(k0..k1, -0.6..0.8));
        t!(chart
            .configure_mesh()
            .x_desc("K, sampled vocabularies (nested prefixes E0001…)")
            .y_desc("mean ρ")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .label_style((FONT, 13))
            .draw());
        t!(chart.draw_series(DashedLineSeries::new(
            vec![(k0, REPRODUCES), (k1, REPRODUCES)],
            6,
            4,
            GREY.stroke_width(2)
        )))
        .label(format!("{REPRODUCES}: \"reproduces Table 2\""))
        .legend(legend_line(GREY));
        for (i, (label, pick)) in [
            ("maximum", (|r: &AtK| r.max) as fn(&AtK) -> Option<f64>),
            ("median", |r: &AtK| r.median),
        ]
        .into_iter()
        .enumerate()
        {
            let c = colour(if i == 0 { 2 } else { 0 });
            let points: Vec<(f64, f64)> = self
                .rows
                .iter()
                .filter_map(|r| Some((r.k as f64, pick(r)?)))
                .collect();
            t!(chart.draw_series(LineSeries::new(points.clone(), c.stroke_width(2))))
                .label(label)
                .legend(legend_line(c));
            t!(chart.draw_series(points.iter().map(|p| Circle::new(*p, 4, c.filled()))));
        }
        framed_legend(&mut chart, SeriesLabelPosition::UpperRight)?;

        // The verdict grid: row 0 is Table 2, then the rules in the document's order.
        let n_rows = self.rules.len() + 1;
        let n_cols = self.rows.len().max(1);
        let mut grid = t!(ChartBuilder::on(&bottom)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(230)
            .build_cartesian_2d(0.0..n_cols as f64, 0.0..n_rows as f64));
        t!(grid
            .configure_mesh()
            .disable_mesh()
            .y_labels(0)
            .x_labels(0)
            .x_desc("K; green: supported (Table 2: typical), orange: contradicted (Table 2: unreachable), yellow: lucky, grey: inconclusive")
            .label_style((FONT, 13))
            .draw());
        let y_of = |row: usize| (n_rows - row) as f64 - 0.5;
        let font = |h: HPos| {
            (FONT, 13)
                .into_font()
                .color(&BLACK)
                .pos(Pos::new(h, VPos::Center))
        };
        let labels = std::iter::once("Table 2 (null distribution)".to_owned())
            .chain(self.rules.iter().map(|r| r.id.to_owned()));
        t!(grid.draw_series(labels.enumerate().map(|(row, l)| {
            EmptyElement::at((0.0, y_of(row))) + Text::new(l, (-8, 0), font(HPos::Right))
        })));
        for (col, at) in self.rows.iter().enumerate() {
            let x = col as f64;
            t!(grid.draw_series(std::iter::once(
                EmptyElement::at((x + 0.5, 0.0))
                    + Text::new(at.k.to_string(), (0, 14), font(HPos::Center))
            )));
            let cells = std::iter::once(table2_colour(at.table2_verdict)).chain(
                self.rules.iter().map(|r| {
                    at.verdicts
                        .get(r.id)
                        .map_or(LIGHT, |v| VERDICTS[verdict_index(v)].1)
                }),
            );
            t!(grid.draw_series(cells.enumerate().map(|(row, c)| {
                let y = y_of(row);
                Rectangle::new([(x + 0.04, y - 0.44), (x + 0.96, y + 0.44)], c.filled())
            })));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;
    use crate::report::ensemble::null::{Summary, null_distribution_of, permutation_baseline};
    use crate::report::ensemble::units::StabilityClass;

    #[test]
    fn thousands_are_separated() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(1000), "1,000");
        assert_eq!(thousands(525_691), "525,691");
        assert_eq!(thousands(1_000_000), "1,000,000");
    }

    /// Six points in a tight cluster (the round head's V1–V6): no two labels overlap, and no
    /// label covers a point.
    #[test]
    fn labels_are_placed_clear_of_each_other_and_of_the_points() {
        let points = [
            (100, 100),
            (104, 98),
            (110, 104),
            (96, 106),
            (102, 112),
            (300, 50),
        ];
        let offsets = place_labels(&points);
        let boxes: Vec<(i32, i32, i32, i32)> = points
            .iter()
            .zip(&offsets)
            .map(|(&(x, y), &(dx, dy))| {
                (x + dx, y + dy - LABEL_BOX.1, x + dx + LABEL_BOX.0, y + dy)
            })
            .collect();
        let overlaps = |a: (i32, i32, i32, i32), b: (i32, i32, i32, i32)| {
            a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
        };
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                assert!(!overlaps(*a, *b), "{a:?} {b:?}");
            }
            for &(x, y) in &points {
                assert!(
                    !overlaps(*a, (x - 5, y - 5, x + 5, y + 5)),
                    "{a:?} ({x}, {y})"
                );
            }
        }
        // A point alone keeps the first offset.
        assert_eq!(offsets[5], LABEL_OFFSETS[0]);
    }

    const FILES: [&str; 10] = [
        "ensemble_null_rho.svg",
        "ensemble_null_rho.png",
        "ensemble_bdi_lp.svg",
        "ensemble_bdi_lp.png",
        "ensemble_flx_bdi.svg",
        "ensemble_flx_bdi.png",
        "ensemble_rules_forest.svg",
        "ensemble_rules_forest.png",
        "ensemble_by_k.svg",
        "ensemble_by_k.png",
    ];

    fn class() -> StabilityClass {
        StabilityClass {
            sequences: 0,
            step_flx: None,
            dont_care_step_share: None,
        }
    }

    fn row(name: &str, flx: f64, bdi: [f64; 3], lp: [f64; 3]) -> VocabularyRow {
        let mut values = BTreeMap::new();
        for (i, l) in ["O", "V", "R"].iter().enumerate() {
            values.insert(format!("LP_{l}"), Some(lp[i]));
            values.insert(format!("BDI_{l}"), Some(bdi[i]));
            values.insert(format!("Rob_{l}"), None);
        }
        VocabularyRow {
            name: name.to_owned(),
            sampled: name.starts_with('E'),
            size: 6,
            co: 0.5,
            co_exact: "1/2".into(),
            flx,
            flx_exact: String::new(),
            stratum: None,
            values,
            heads: BTreeMap::new(),
            position_stable: class(),
            form_stable: class(),
            form_and_position_stable: class(),
        }
    }

    fn rule(
        id: &'static str,
        estimate: Option<f64>,
        interval: Option<[f64; 2]>,
        verdict: &'static str,
        direction: i8,
    ) -> RuleResult {
        RuleResult {
            id,
            claim: if id == "flx_raises_bdi" {
                "Flx raises the BDI (in words)"
            } else {
                id
            },
            statistic: "",
            estimate,
            interval,
            verdict,
            qualifier: None,
            direction,
            theta0: 0.0,
            min_effect: 0.2,
            per_head: BTreeMap::new(),
            dropped: 0,
            precondition: String::new(),
            precondition_met: true,
            bonferroni_interval: interval,
            bonferroni_verdict: verdict,
            mde: Some(0.15),
            power: crate::report::ensemble::power::Power::of(&[0.0, 0.1], 0.2),
        }
    }

    fn null() -> NullDistribution {
        let mut counts = vec![0; 40];
        counts[22] = 3;
        counts[25] = 5;
        counts[31] = 2;
        let summary = Summary {
            median: Some(0.27),
            p05: Some(0.1),
            p95: Some(0.55),
            max: Some(0.58),
        };
        NullDistribution {
            consistent_sets: 10,
            sets: 10,
            method: "enumerated",
            undefined: 0,
            mean_rho: summary.clone(),
            share_mean_rho_ge_0_5: Some(0.2),
            best_set: ["E0003", "E0001", "E0007", "E0002", "E0005", "E0004"]
                .map(String::from)
                .to_vec(),
            equal_ranks: summary,
            column_rho_median: BTreeMap::new(),
            histogram: Histogram {
                lo: -1.0,
                width: 0.05,
                counts,
            },
            ours_mean_rho: Some(0.31),
            ours_equal_ranks: Some(20),
            ours_percentile: Some(0.6),
            verdict: "lucky",
            one_in: Some(5.0),
            max_under_permutation: None,
        }
    }

    fn rows() -> Vec<VocabularyRow> {
        let mut rows: Vec<VocabularyRow> = (1..=8)
            .map(|i| {
                let x = i as f64;
                row(
                    &format!("E{i:04}"),
                    0.05 * x,
                    [x, 2.0 * x, 0.5 * x],
                    [300.0 - 20.0 * x, 250.0, 301.0],
                )
            })
            .collect();
        rows.push(row("V1", 0.0, [3.0, 4.0, 5.0], [120.0, 80.0, 60.0]));
        rows.push(row("V6", 0.25, [9.0, 1.0, 0.0], [40.0, 301.0, 10.0]));
        rows
    }

    fn rules() -> Vec<RuleResult> {
        vec![
            rule(
                "flx_raises_bdi",
                Some(0.4),
                Some([0.25, 0.55]),
                "supported",
                1,
            ),
            rule(
                "flx_bdi_rank",
                Some(0.1),
                Some([-0.2, 0.3]),
                "inconclusive",
                1,
            ),
            RuleResult {
                min_effect: 10.0,
                ..rule(
                    "fewer_episodes",
                    Some(12.0),
                    Some([5.0, 20.0]),
                    "contradicted",
                    -1,
                )
            },
            rule("no_estimate", None, None, "inconclusive", 1),
        ]
    }

    /// Writes the plots into a fresh folder (the bundled font: nothing is ever skipped).
    fn write(parts: &Parts) -> (tempfile::TempDir, Vec<String>) {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let files = write_parts(parts, &dir.path().join("plots")).expect("plots are written");
        (dir, files)
    }

    fn read(dir: &tempfile::TempDir, name: &str) -> Vec<u8> {
        std::fs::read(dir.path().join("plots").join(name)).expect("the file is there")
    }

    #[test]
    fn writes_the_ten_files_deterministically() {
        let (rows, null, baseline, rules) = (rows(), null(), permutation_baseline(500), rules());
        let by_k: Vec<AtK> = [80, 100]
            .map(|k| AtK {
                k,
                sets: 10,
                median: Some(0.1),
                max: Some(0.4),
                table2_verdict: "unreachable",
                verdicts: rules.iter().map(|r| (r.id.to_owned(), r.verdict)).collect(),
            })
            .to_vec();
        let parts = Parts {
            rows: &rows,
            null: &null,
            baseline: &baseline,
            rules: &rules,
            by_k: &by_k,
        };
        let (a, files) = write(&parts);
        assert_eq!(files, FILES);
        for f in FILES {
            assert!(!read(&a, f).is_empty(), "{f} is empty");
        }
        let (b, _) = write(&parts);
        for f in FILES.iter().filter(|f| f.ends_with(".svg")) {
            assert_eq!(read(&a, f), read(&b, f), "{f} differs between two runs");
        }
        let text = |f| String::from_utf8(read(&a, f)).expect("SVG is text");
        let null_svg = text("ensemble_null_rho.svg");
        assert!(null_svg.contains("best set, mean ρ = 0.580: E0003, E0001"));
        assert!(null_svg.contains("our V1–V6, mean ρ = 0.310"));
        let scatter = text("ensemble_bdi_lp.svg");
        assert!(scatter.contains("\nV6\n") && scatter.contains("lower is better"));
        assert!(
            !scatter.contains("\nE0001\n"),
            "sampled points are not labelled"
        );
        let forest = text("ensemble_rules_forest.svg");
        // Each rule by its claim in words.
        assert!(!forest.contains("flx_raises_bdi"));
        for id in [
            "Flx raises the BDI (in words)",
            "no_estimate",
            "no estimate",
            "contradicted (1)",
        ] {
            assert!(forest.contains(id), "forest lacks {id}");
        }
        let by_k_svg = text("ensemble_by_k.svg");
        for label in ["Table 2 (null distribution)", "flx_raises_bdi", "\n100\n"] {
            assert!(by_k_svg.contains(label), "by_k lacks {label:?}");
        }
    }

    #[test]
    fn empty_inputs_still_draw() {
        let null = null_distribution_of(&[], None);
        let baseline = permutation_baseline(200);
        let parts = Parts {
            rows: &[],
            null: &null,
            baseline: &baseline,
            rules: &[],
            by_k: &[],
        };
        let (dir, files) = write(&parts);
        assert_eq!(files, FILES);
        let svg = String::from_utf8(read(&dir, "ensemble_null_rho.svg")).expect("text");
        assert!(svg.contains("no consistent six-set"));
        assert!(svg.contains("permutation baseline"));
    }

    #[test]
    fn effects_are_oriented_in_units_of_the_minimum_effect() {
        let mut r = rule("r", Some(0.3), Some([0.2, 0.45]), "supported", -1);
        r.theta0 = 0.5;
        r.min_effect = 0.1;
        let (e, iv) = oriented(&r);
        let (lo, hi) = iv.expect("an interval");
        assert!((e.expect("an estimate") - 2.0).abs() < 1e-9);
        assert!((lo - 0.5).abs() < 1e-9 && (hi - 3.0).abs() < 1e-9);
        r.min_effect = 0.0;
        assert_eq!(oriented(&r), (None, None));
        assert_eq!(
            oriented(&rule("n", None, None, "inconclusive", 1)),
            (None, None)
        );
        assert_eq!(span(std::iter::empty(), true), (0.0, 1.0));
        assert_eq!(shares(&null_distribution_of(&[], None).histogram), None);
    }
}
