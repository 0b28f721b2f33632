//! A stale docs/crowdnav.md fails `cargo test`: its setup and smoke table must be what `cargo
//! xtask crowdnav` writes. The full table (1,000 episodes per configuration, and measured
//! wall times) is read back and checked instead (`xtask::crowdnav`'s check module): rebuilt
//! from its own figures it must be the committed text, its rates must be counts of its
//! episodes that add up, its times must scale, and no row may show fewer outcomes of a kind
//! than its first episodes, the smoke table's, give now. A copy with one figure altered must
//! fail.

use xtask::crowdnav as cn;
use xtask::sections::with_cell;

#[test]
fn docs_crowdnav_md_is_up_to_date() {
    let current = std::fs::read_to_string(xtask::workspace_root().join(cn::CROWDNAV_PATH))
        .unwrap_or_default();
    let smoke = cn::smoke_tallies();
    let full = cn::FULL_SECTION.of(&current);
    let fresh = cn::FULL_SECTION.assemble(&cn::fast_text(&smoke), &full);
    assert!(
        xtask::fresh::same_at_printed_precision(&current, &fresh),
        "{} is stale: run `cargo xtask crowdnav --quick` (or `cargo xtask crowdnav`) and commit",
        cn::CROWDNAV_PATH
    );
    let problems = cn::full_problems(&full, &smoke);
    assert!(
        problems.is_empty(),
        "{}'s full table does not hold together; run `cargo xtask crowdnav`:\n{problems}",
        cn::CROWDNAV_PATH
    );
    a_copy_with_a_figure_altered_fails(&full, &smoke);
}

fn a_copy_with_a_figure_altered_fails(full: &str, smoke: &[cn::Tally]) {
    // Rows: ppide oracle, cv, ar, bp, astar ..., spacetime; cells: planner, predictor,
    // safety, episodes, success, collision, timeout, mean time, late.
    let set =
        |cell: (usize, usize, usize), to: &'static str| with_cell(full, cell, move |_| to.into());
    let heading = full
        .lines()
        .find(|l| l.starts_with("## "))
        .expect("a heading");
    let fewer = heading.replacen("## 1", "## 2", 1);
    let altered = [
        ("a success rate", set((0, 1, 4), "0.990")),
        ("a row's episodes", set((0, 2, 3), "999")),
        ("a mean time below the straight run", set((0, 0, 7), "7.50")),
        (
            "late successes beyond the successes",
            set((0, 8, 8), "1001"),
        ),
        // One success and 999 collisions add up, but the smoke table's two episodes, run
        // now, are both successes.
        (
            "fewer successes than the first episodes",
            set((0, 0, 4), "0.001").and_then(|t| with_cell(&t, (0, 0, 5), |_| "0.999".into())),
        ),
        ("a published figure", set((0, 9, 4), "0.99")),
        ("a row's label", set((0, 3, 1), "cv")),
        ("a wall time", set((1, 1, 2), "300.0")),
        ("a CPU time only on one side", set((1, 2, 3), "n/a")),
        (
            "the number of episodes",
            Some(full.replacen(heading, &fewer, 1)),
        ),
        (
            "the load average",
            Some(full.replacen("when the run began", "when it all began", 1)),
        ),
    ];
    for (what, text) in altered {
        let text = text.unwrap_or_else(|| panic!("{what}: no such cell to alter"));
        assert_ne!(text, full, "{what}: nothing altered");
        let problems = cn::full_problems(&text, smoke);
        assert!(!problems.is_empty(), "{what} altered, and the check passes");
    }
}
