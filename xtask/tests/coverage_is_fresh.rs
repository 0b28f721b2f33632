//! A stale docs/coverage.md fails `cargo test`: its fast section (the kinematic predictors)
//! must be what `cargo xtask coverage` writes, numbers to within one unit in their last
//! printed digit (`xtask::fresh`). The full section (AR, RBF, BP, the tuning, the pooling)
//! takes minutes to measure, so it is read back and checked instead (`xtask::coverage`'s
//! check module): rebuilt from its own figures it must be the committed text, its derived
//! figures must follow from the ones they come from by the builder's rules, and cv's rows,
//! measured now, must be the committed ones. A copy with one figure altered must fail.

use xtask::coverage as cov;
use xtask::sections::with_cell;

#[test]
fn docs_coverage_md_is_up_to_date() {
    let root = xtask::workspace_root();
    let data = cov::load().expect("data/eth-ucy is in the repository");
    let current = std::fs::read_to_string(root.join(cov::COVERAGE_PATH)).unwrap_or_default();
    let cheap = cov::cheap(&data);
    let full = cov::FULL_SECTION.of(&current);
    let fresh = cov::FULL_SECTION.assemble(&cov::fast_text(&cheap.fast), &full);
    assert!(
        xtask::fresh::same_at_printed_precision(&current, &fresh),
        "{} is stale: run `cargo xtask coverage --quick` (or `cargo xtask coverage`) and commit",
        cov::COVERAGE_PATH
    );
    let problems = cov::full_problems(&full, &cheap);
    assert!(
        problems.is_empty(),
        "{}'s full section does not hold together; run `cargo xtask coverage`:\n{problems}",
        cov::COVERAGE_PATH
    );
    a_copy_with_a_figure_altered_fails(&full, &cheap);
}

/// Adds `by` to the first figure of a cell.
fn bump(cell: &str, by: f64) -> String {
    let end = cell.find([' ', '*']).unwrap_or(cell.len());
    let x: f64 = cell[..end].parse().expect("a figure first");
    let decimals = cell[..end].split_once('.').map_or(0, |(_, d)| d.len());
    format!("{:.decimals$}{}", x + by, &cell[end..])
}

/// Adds `by` to the second figure of an `a / b` cell.
fn bump_second(cell: &str, by: f64) -> String {
    let (a, b) = cell.split_once(" / ").expect("an `a / b` cell");
    format!("{a} / {}", bump(b, by))
}

/// Each alteration of the committed full section must be caught.
fn a_copy_with_a_figure_altered_fails(full: &str, cheap: &cov::Cheap) {
    let tables = xtask::sections::tables(full);
    let row_of = |t: usize, data: &str, kind: &str| {
        tables[t]
            .rows
            .iter()
            .position(|r| r[0] == data && r[1] == kind)
            .expect("the row is in the table")
    };
    let scored = |t: usize| tables[t].header.len() - 2;
    let chosen = (0..tables[3].rows.len())
        .flat_map(|r| (2..tables[3].rows[r].len()).map(move |c| (r, c)))
        .find(|&(r, c)| tables[3].rows[r][c].contains("(chosen)"))
        .expect("a chosen cell");
    let flip = |v: &str| if v == "met" { "missed" } else { "met" }.to_string();
    let unmark = |c: &str| c.trim_end_matches(" **(chosen)**").to_string();
    let moved = with_cell(full, (3, chosen.0, chosen.1), unmark).and_then(|t| {
        with_cell(&t, (3, (chosen.0 + 1) % 20, 2), |c| {
            format!("{c} **(chosen)**")
        })
    });
    let eth_ar = row_of(4, "ETH", "ar");
    let altered = [
        (
            "an AR lead's coverage",
            with_cell(full, (0, 0, 2), |c| bump(c, 3.0)),
        ),
        (
            "a count scored",
            with_cell(full, (0, 0, scored(0)), |c| bump(c, 1.0)),
        ),
        (
            "a row's worst gap",
            with_cell(full, (1, 3, scored(1) + 1), |c| bump(c, 0.5)),
        ),
        (
            "a target's figure",
            with_cell(full, (2, 1, 1), |c| bump(c, 0.3)),
        ),
        (
            "cv's target figure",
            with_cell(full, (2, 0, 2), |c| bump(c, 0.2)),
        ),
        ("a verdict", with_cell(full, (2, 2, 3), flip)),
        ("the chosen cell", moved),
        (
            "the defaults' radius",
            with_cell(full, (3, chosen.0, chosen.1), |c| bump_second(c, 0.05)),
        ),
        (
            "a tuning cell's gap",
            with_cell(full, (3, 0, 3), |c| bump(c, -3.0)),
        ),
        (
            "cv's pooling, per obstacle",
            with_cell(full, (4, 0, 2), |c| bump(c, 0.5)),
        ),
        (
            "AR's pooling, by class",
            with_cell(full, (4, eth_ar, 4), |c| bump(c, 0.4)),
        ),
        (
            "the stated setup",
            Some(full.replacen("40 rounds each", "30 rounds each", 1)),
        ),
    ];
    for (what, text) in altered {
        let text = text.unwrap_or_else(|| panic!("{what}: no such cell to alter"));
        assert_ne!(text, full, "{what}: nothing altered");
        let problems = cov::full_problems(&text, cheap);
        assert!(!problems.is_empty(), "{what} altered, and the check passes");
    }
}
