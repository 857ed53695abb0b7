//! `table2.md` and `report.md`: the report document as Markdown.

use std::fmt::Write;

use super::table2::{COLUMNS, head_letter};
use super::{GridResults, ReportDocument};

/// `x` with `digits` decimals, "–" where there is none (every report page writes missing
/// values so).
pub(crate) fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("–".into(), |v| format!("{v:.digits$}"))
}

/// The value behind one cell of the table, short.
fn value(doc: &ReportDocument, vocabulary: &str, column: &str) -> String {
    let Some(row) = doc.table.values.get(vocabulary) else {
        return "–".into();
    };
    let (kind, letter) = column.split_once('_').unwrap_or((column, ""));
    match kind {
        "Co" => format!("{:.3}", row.co),
        "Flx" => format!("{:.3}", row.flx),
        "LP" => row.lp.get(letter).map_or("–".into(), |l| {
            format!(
                "{:.1} ep, AUC {:.2}",
                l.mean_episodes_to_full_success, l.auc
            )
        }),
        "BDI" => opt(row.bdi.get(letter).copied(), 2),
        _ => row.robustness.get(letter).map_or("–".into(), |r| {
            format!("{}/{} = {}", r.succeeded, r.tried, opt(r.share, 2))
        }),
    }
}

fn rank(
    map: &std::collections::BTreeMap<String, std::collections::BTreeMap<String, usize>>,
    v: &str,
    c: &str,
) -> String {
    map.get(v)
        .and_then(|r| r.get(c))
        .map_or("–".into(), |r| r.to_string())
}

/// `table2.md`: ours beside the paper's, cell by cell, with the values.
pub fn table2(doc: &ReportDocument) -> String {
    let t = &doc.table;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Table 2: final ranking of vocabularies, ours beside the paper's\n"
    );
    let _ = writeln!(
        s,
        "Experiment `{}` (config {}), {} of {} cells ok{}. Each cell: **our rank** / the \
         paper's rank. Co and Flx rank 1 = least value; the other columns rank 1 = best. \
         O, V, R = original, vertical, round head. How each value is computed: \
         docs/report.md.\n",
        doc.experiment,
        &doc.config_hash[..12.min(doc.config_hash.len())],
        doc.cells_ok,
        doc.cells_expected,
        if doc.full_paper_grid {
            ", the paper's full grid"
        } else {
            ", NOT the paper's full grid: columns of missing heads or grounds are empty"
        }
    );
    let _ = writeln!(s, "| Vocabulary | {} |", COLUMNS.join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(COLUMNS.len()));
    for v in &t.vocabularies {
        let cells: Vec<String> = COLUMNS
            .iter()
            .map(|c| {
                let ours = rank(&t.ours, v, c);
                let paper = rank(&t.paper, v, c);
                if ours == paper {
                    format!("**{ours}** / {paper} ✓")
                } else {
                    format!("**{ours}** / {paper}")
                }
            })
            .collect();
        let _ = writeln!(s, "| {v} | {} |", cells.join(" | "));
    }
    let _ = writeln!(
        s,
        "\n{} of {} ranks equal the paper's{}.\n",
        t.equal_ranks.0,
        t.equal_ranks.1,
        agreement_split(&doc.readings.agreement)
    );
    let _ = writeln!(s, "## Agreement per column\n");
    let _ = writeln!(
        s,
        "| Column | Spearman ρ | Kendall τ-b | bootstrap ρ median [2.5%, 97.5%] |"
    );
    let _ = writeln!(s, "|---|---|---|---|");
    for c in COLUMNS {
        let ci = &t.rank_stability.spearman[c];
        let _ = writeln!(
            s,
            "| {c} | {} | {} | {} [{}, {}] |",
            opt(t.spearman[c], 3),
            opt(t.kendall[c], 3),
            opt(ci.median, 3),
            opt(ci.low_2_5, 3),
            opt(ci.high_97_5, 3)
        );
    }
    let _ = writeln!(
        s,
        "\nρ and τ are undefined (–) where a column is constant on one side.\n"
    );
    readings(&mut s, &doc.readings);
    let _ = writeln!(s, "## The values behind our ranks\n");
    let _ = writeln!(
        s,
        "LP: mean episodes until the greedy policy solves every initial position (a seed that \
         never does counts episodes + 1), then the training success AUC. BDI: the flat \
         cell's BDI. Rob: flat solutions that still succeed on the slopes / replayed.\n"
    );
    let _ = writeln!(s, "| Vocabulary | {} |", COLUMNS.join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(COLUMNS.len()));
    for v in &t.vocabularies {
        let cells: Vec<String> = COLUMNS.iter().map(|c| value(doc, v, c)).collect();
        let _ = writeln!(s, "| {v} | {} |", cells.join(" | "));
    }
    let _ = writeln!(s, "\n## Rank stability\n");
    let _ = writeln!(
        s,
        "{} ({} replicates, seed {}). Share of replicates giving each rank:\n",
        t.rank_stability.method, t.rank_stability.replicates, t.rank_stability.seed
    );
    let _ = writeln!(s, "| Vocabulary | Column | rank: share |");
    let _ = writeln!(s, "|---|---|---|");
    for v in &t.vocabularies {
        for c in COLUMNS.iter().skip(2) {
            let Some(hist) = t
                .rank_stability
                .rank_frequencies
                .get(v)
                .and_then(|r| r.get(*c))
            else {
                continue;
            };
            let h: Vec<String> = hist
                .iter()
                .map(|(r, f)| format!("{r}: {:.0}%", 100.0 * f))
                .collect();
            let _ = writeln!(s, "| {v} | {c} | {} |", h.join(", "));
        }
    }
    if let Some(k) = &doc.knockdown_seeds {
        knockdown_seeds(&mut s, k);
    }
    s
}

/// The BDI columns ranked again under each knockdown seed.
fn knockdown_seeds(s: &mut String, k: &super::knockdown_seeds::KnockdownSeeds) {
    let seeds: Vec<String> = k.seeds.iter().map(|x| x.to_string()).collect();
    let _ = writeln!(s, "\n## BDI over knockdown seeds\n");
    let _ = writeln!(
        s,
        "{}. Seeds {} (the first is the grid's own). Ranks per seed, then BDI per seed:\n",
        k.method,
        seeds.join(", ")
    );
    let _ = writeln!(s, "| Column | Vocabulary | ranks | BDI |");
    let _ = writeln!(s, "|---|---|---|---|");
    let columns = || COLUMNS.iter().filter(|c| k.ranks.contains_key(**c));
    for column in columns() {
        for (v, ranks) in &k.ranks[*column] {
            let r: Vec<String> = ranks
                .iter()
                .map(|r| r.map_or("–".into(), |r| r.to_string()))
                .collect();
            let b: Vec<String> = k.bdi[*column][v].iter().map(|x| opt(*x, 1)).collect();
            let _ = writeln!(s, "| {column} | {v} | {} | {} |", r.join(" "), b.join(" "));
        }
    }
    let _ = writeln!(
        s,
        "\n| Column | ρ vs paper per seed | median ρ | ranks equal to the grid's |"
    );
    let _ = writeln!(s, "|---|---|---|---|");
    for column in columns() {
        let r: Vec<String> = k.spearman[*column].iter().map(|x| opt(*x, 2)).collect();
        let same =
            k.same_rank_as_grid[*column].map_or("–".into(), |x| format!("{:.0}%", 100.0 * x));
        let _ = writeln!(
            s,
            "| {column} | {} | {} | {same} |",
            r.join(" "),
            opt(k.spearman_median[*column], 2)
        );
    }
}

/// `report.md`: one page that tells the story and links the rest.
pub fn report(
    results: &GridResults,
    doc: &ReportDocument,
    plots: &[String],
    plots_skipped: Option<&str>,
    films: &[String],
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Standing up with motor primitives: our reproduction\n");
    let _ = writeln!(
        s,
        "Experiment `{}`, config hash `{}`, MuJoCo {}. {} of {} cells ok.{}\n",
        doc.experiment,
        doc.config_hash,
        results.experiment.mujoco,
        doc.cells_ok,
        doc.cells_expected,
        if doc.full_paper_grid {
            " This is the paper's full grid (6 vocabularies × 3 heads × 9 grounds)."
        } else {
            " This is **not** the paper's full grid: the report covers only the cells listed."
        }
    );
    let _ = writeln!(
        s,
        "- [Table 2, ours beside the paper's](table2.md) (machine-readable: \
         [table2.json](table2.json)): {} of {} ranks equal the paper's{}.",
        doc.table.equal_ranks.0,
        doc.table.equal_ranks.1,
        agreement_split(&doc.readings.agreement)
    );
    let means: Vec<String> = doc
        .readings
        .families
        .iter()
        .map(|f| {
            let rho: Vec<f64> = f.readings.iter().filter_map(|r| r.mean_spearman).collect();
            let headline = f
                .readings
                .iter()
                .find(|r| r.headline)
                .and_then(|r| r.mean_spearman);
            let lo = rho.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = rho.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            format!(
                "{} {} (the {} readings: {} to {})",
                f.family,
                opt(headline, 2),
                f.readings.len(),
                opt(rho.first().map(|_| lo), 2),
                opt(rho.first().map(|_| hi), 2)
            )
        })
        .collect();
    let _ = writeln!(
        s,
        "- Mean ρ over the heads, headline reading and the range over every documented reading \
         ([table2.md](table2.md), \"Other readings\"): {}.",
        means.join("; ")
    );
    let _ = writeln!(
        s,
        "- Per-cell results: `summary.csv`, `summary.json`, `cells/`.\n"
    );
    if !results.not_ok.is_empty() {
        let _ = writeln!(s, "## Cells without a result\n");
        for (key, status, reason) in &results.not_ok {
            let _ = writeln!(s, "- {key}: {status} {reason}");
        }
        let _ = writeln!(s);
    }
    let _ = writeln!(s, "## Spearman ρ per column (ours vs the paper)\n");
    let rho: Vec<String> = COLUMNS
        .iter()
        .map(|c| format!("{c} {}", opt(doc.table.spearman[*c], 2)))
        .collect();
    let _ = writeln!(s, "{}\n", rho.join(" · "));
    let _ = writeln!(s, "## Section 5 claims\n");
    let _ = writeln!(s, "| Claim | Outcome | Evidence |");
    let _ = writeln!(s, "|---|---|---|");
    for c in &doc.claims {
        let _ = writeln!(
            s,
            "| {} | **{}** | {} |",
            c.claim,
            c.outcome.label(),
            c.evidence.replace('|', "/")
        );
    }
    let _ = writeln!(s, "\n## Plots\n");
    match plots_skipped {
        Some(why) => {
            let _ = writeln!(s, "No plots: {why}\n");
        }
        None => {
            for p in plots.iter().filter(|p| p.ends_with(".svg")) {
                let png = p.replace(".svg", ".png");
                let _ = writeln!(s, "![{p}](plots/{p})  ([PNG](plots/{png}))\n");
            }
        }
    }
    if !films.is_empty() {
        let _ = writeln!(s, "## MiniDog6M standing up\n");
        let _ = writeln!(
            s,
            "Rendered with MuJoCo's own renderer, headless: for each head, the shortest V5 \
             solution from every class that has one, re-simulated from its canonical initial \
             state through the search's execution path (`runner render --cell V5_<head>_flat \
             --class all --out render/<head>.gif`; docs/report.md).\n"
        );
        for f in films {
            let head = f.trim_start_matches("render/").trim_end_matches(".gif");
            let _ = writeln!(s, "![{head} head standing up]({f})\n");
        }
    }
    let _ = writeln!(s, "## Reached initial positions (flat ground)\n");
    for &head in &results.heads {
        let letter = head_letter(head);
        let positions: Vec<String> = results
            .vocabularies
            .iter()
            .find_map(|v| results.flat_cell(v, head))
            .map(|c| {
                c.cell
                    .initial_positions
                    .iter()
                    .map(|(p, r)| format!("{p} {}", if r.reachable { "yes" } else { "no" }))
                    .collect()
            })
            .unwrap_or_default();
        let _ = writeln!(s, "- {head} ({letter}): {}", positions.join(", "));
    }
    s
}

/// ": 12 of 12 by construction (Co, Flx), 13 of 54 emergent (chance: 9.0 expected, …)".
fn agreement_split(a: &super::readings::Agreement) -> String {
    let chance = a.chance.as_ref().map_or(String::new(), |c| {
        format!(
            "; by chance {:.1} emergent ranks are expected (95th percentile {:.0}; {} \
             permutations of our ranks within each column, seed {} stream {}), and {:.1}% of \
             the permutations reach {} or more",
            c.mean,
            c.p95,
            c.permutations,
            c.seed,
            c.stream,
            100.0 * c.share_at_least_ours,
            a.emergent.equal
        )
    });
    format!(
        ": {} of {} by construction (Co, Flx), {} of {} emergent{chance}",
        a.by_construction.equal, a.by_construction.compared, a.emergent.equal, a.emergent.compared
    )
}

/// Every reading's ranks and ρ per column, the headline first and marked.
fn readings(s: &mut String, r: &super::readings::Readings) {
    let _ = writeln!(s, "## Other readings of the paper\n");
    let _ = writeln!(
        s,
        "Where the paper leaves a choice open, each defensible reading computed from the same \
         cells (definitions and worked examples: docs/indices.md and docs/report.md, \
         \"Other readings\"). The headline (**bold**) is the reading fixed before any result; \
         the others are shown beside it, not chosen from. Ranks are listed in vocabulary order \
         ({}).\n",
        r.families
            .first()
            .and_then(|f| f.readings.first())
            .map(|x| x.ranks.keys().cloned().collect::<Vec<_>>().join(", "))
            .unwrap_or_default()
    );
    for f in &r.families {
        let _ = writeln!(s, "### {}\n", f.family);
        let header: Vec<String> = f.columns.iter().map(|c| format!("{c} ranks | ρ")).collect();
        let _ = writeln!(s, "| Reading | {} | mean ρ |", header.join(" | "));
        let _ = writeln!(s, "|---|{}---|", "---|---|".repeat(f.columns.len()));
        for reading in &f.readings {
            let cells: Vec<String> = f
                .columns
                .iter()
                .map(|c| {
                    let ranks: Vec<String> = reading
                        .ranks
                        .values()
                        .map(|row| row.get(c).map_or("–".to_owned(), |r| r.to_string()))
                        .collect();
                    format!(
                        "{} | {}",
                        ranks.join(" "),
                        opt(reading.spearman.get(c).copied().flatten(), 3)
                    )
                })
                .collect();
            let name = if reading.headline {
                format!("**{}** (headline)", reading.id)
            } else {
                reading.id.clone()
            };
            let _ = writeln!(
                s,
                "| {name}: {} | {} | {} |",
                reading.definition,
                cells.join(" | "),
                opt(reading.mean_spearman, 3)
            );
        }
        let _ = writeln!(s);
    }
}
