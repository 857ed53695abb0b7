//! The multiverse's plots (docs/physics.md, "Influence"), each as SVG and PNG with the report's
//! font and palette: a tornado plot of each parameter's influence at its two levels, and the
//! parameter-level × column heat map of 1 − ρ with the baseline. Both are functions of
//! physics.json alone.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::{Influence, PhysicsDocument};
use crate::report::ReportError;
use crate::report::ensemble::null::EMERGENT;
use crate::report::plots::{FONT, Plot, colour, write_plot};

macro_rules! t {
    ($e:expr) => {
        $e.map_err(|e| e.to_string())?
    };
}

const ROW_PX: u32 = 34;
const NO_VALUE: RGBColor = RGBColor(220, 220, 220);

/// Writes the plots into `dir`; returns the file names written.
pub fn write_all(doc: &PhysicsDocument, dir: &Path) -> Result<Vec<String>, ReportError> {
    crate::report::plots::prepare_dir(dir)?;
    let mut written = Vec::new();
    write_plot(
        dir,
        &Tornado {
            rows: &doc.influence,
        },
        &mut written,
    )?;
    write_plot(
        dir,
        &HeatMap {
            rows: &doc.influence,
        },
        &mut written,
    )?;
    Ok(written)
}

fn label_font(h: HPos, size: u32) -> TextStyle<'static> {
    (FONT, size)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(h, VPos::Center))
}

/// A level drawn lighter when its variant is not valid.
fn shade(c: RGBColor, valid: bool) -> RGBColor {
    if valid {
        c
    } else {
        let mix = |x: u8| ((x as u16 + 2 * 255) / 3) as u8;
        RGBColor(mix(c.0), mix(c.1), mix(c.2))
    }
}

struct Tornado<'a> {
    rows: &'a [Influence],
}

impl Plot for Tornado<'_> {
    fn name(&self) -> String {
        "physics_influence".into()
    }
    fn size(&self) -> (u32, u32) {
        (900, 150 + ROW_PX * self.rows.len().max(1) as u32)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        t!(root.fill(&WHITE));
        let n = self.rows.len().max(1) as f64;
        let top = self
            .rows
            .iter()
            .flat_map(|r| [r.low, r.high])
            .flatten()
            .fold(0.5_f64, f64::max)
            * 1.1;
        let mut chart = t!(ChartBuilder::on(root)
            .caption(
                "Influence of each parameter on our Table 2 ranks (most influential first)",
                (FONT, 16),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(170)
            .build_cartesian_2d(0.0..top, 0.0..n));
        t!(chart
            .configure_mesh()
            .disable_y_mesh()
            .y_labels(0)
            .x_desc("mean over the nine emergent columns of 1 − ρ with the baseline's ranks")
            .label_style((FONT, 13))
            .draw());
        let y_of = |i: usize| n - i as f64 - 0.5;
        for (i, r) in self.rows.iter().enumerate() {
            let y = y_of(i);
            for (value, valid, side, c) in [
                (r.low, r.low_valid, 0.0, colour(0)),
                (r.high, r.high_valid, -0.4, colour(1)),
            ] {
                if let Some(v) = value {
                    let (y0, y1) = (y + side + 0.02, y + side + 0.38);
                    let bar = Rectangle::new([(0.0, y0), (v, y1)], shade(c, valid).filled());
                    t!(chart.draw_series(std::iter::once(bar)));
                    let value = EmptyElement::at((v, (y0 + y1) / 2.0))
                        + Text::new(format!("{v:.2}"), (4, 0), label_font(HPos::Left, 11));
                    t!(chart.draw_series(std::iter::once(value)));
                }
            }
            let name = EmptyElement::at((0.0, y))
                + Text::new(r.parameter.clone(), (-8, 0), label_font(HPos::Right, 13));
            t!(chart.draw_series(std::iter::once(name)));
        }
        t!(chart.draw_series(DashedLineSeries::new(
            vec![
                (super::NEGLIGIBLE_INFLUENCE, 0.0),
                (super::NEGLIGIBLE_INFLUENCE, n)
            ],
            5,
            4,
            BLACK.stroke_width(1),
        )));
        let legend = [
            (colour(0), "low level (upper bar)"),
            (colour(1), "high level (lower bar)"),
            (shade(colour(0), false), "light: the variant is not valid"),
            (BLACK, "dashed: negligible below 0.1"),
        ];
        for (k, (c, text)) in legend.iter().enumerate() {
            let dy = 18 * k as i32;
            let mark = EmptyElement::at((top * 0.6, n))
                + Rectangle::new([(0, dy + 6), (14, dy + 18)], c.filled())
                + Text::new(*text, (20, dy + 12), label_font(HPos::Left, 12));
            t!(chart.draw_series(std::iter::once(mark)));
        }
        Ok(())
    }
}

struct HeatMap<'a> {
    rows: &'a [Influence],
}

/// 0 (the baseline's ranking) white, 1 (unrelated) mid red, 2 (reversed) dark red.
fn heat(x: f64) -> RGBColor {
    let t = (x / 2.0).clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(lerp(255.0, 120.0), lerp(255.0, 0.0), lerp(255.0, 20.0))
}

impl Plot for HeatMap<'_> {
    fn name(&self) -> String {
        "physics_heat_map".into()
    }
    fn size(&self) -> (u32, u32) {
        (1000, 140 + 2 * 26 * self.rows.len().max(1) as u32)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        t!(root.fill(&WHITE));
        let rows: Vec<(String, Vec<Option<f64>>)> = self
            .rows
            .iter()
            .flat_map(|r| {
                let pick = |high: bool| {
                    EMERGENT
                        .iter()
                        .map(|c| {
                            let (l, h) = r.per_column[*c];
                            if high { h } else { l }
                        })
                        .collect::<Vec<_>>()
                };
                let mark = |value: Option<f64>, valid: bool| match value {
                    Some(_) if !valid => " (invalid)",
                    _ => "",
                };
                [
                    (
                        format!("{} low{}", r.parameter, mark(r.low, r.low_valid)),
                        pick(false),
                    ),
                    (
                        format!("{} high{}", r.parameter, mark(r.high, r.high_valid)),
                        pick(true),
                    ),
                ]
            })
            .collect();
        let n = rows.len().max(1) as f64;
        let m = EMERGENT.len() as f64;
        let mut chart = t!(ChartBuilder::on(root)
            .caption(
                "1 − ρ of each one-factor variant's ranks with the baseline's, per column \
                 (0 same, 1 unrelated, 2 reversed)",
                (FONT, 16),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(230)
            .build_cartesian_2d(0.0..m, 0.0..n));
        t!(chart
            .configure_mesh()
            .disable_mesh()
            .x_labels(0)
            .y_labels(0)
            .draw());
        for (i, (label, values)) in rows.iter().enumerate() {
            let y = n - i as f64 - 1.0;
            for (j, v) in values.iter().enumerate() {
                let x = j as f64;
                let fill = v.map_or(NO_VALUE, heat);
                let cell = Rectangle::new([(x, y), (x + 1.0, y + 1.0)], fill.filled());
                let text = crate::report::markdown::opt(*v, 2);
                let value = EmptyElement::at((x + 0.5, y + 0.5))
                    + Text::new(text, (0, 0), label_font(HPos::Center, 11));
                t!(chart.draw_series([cell]));
                t!(chart.draw_series(std::iter::once(value)));
            }
            let name = EmptyElement::at((0.0, y + 0.5))
                + Text::new(label.clone(), (-8, 0), label_font(HPos::Right, 12));
            t!(chart.draw_series(std::iter::once(name)));
        }
        for (j, c) in EMERGENT.iter().enumerate() {
            let name = EmptyElement::at((j as f64 + 0.5, 0.0))
                + Text::new(c.to_string(), (0, 14), label_font(HPos::Center, 12));
            t!(chart.draw_series(std::iter::once(name)));
        }
        Ok(())
    }
}
