//! A stale docs/pedestrians.md fails `cargo test`: its fast part (everything but the AR and RBF
//! section, the BP rows and the fit times), its picture and the replay of one crossing must be
//! what `cargo xtask pedestrians` writes, numbers to within one unit in their last printed
//! digit (`xtask::fresh`: the picture's BP predictions go through faer, whose SIMD path
//! depends on the CPU). `cargo xtask pedestrians --check` also regenerates AR and RBF
//! (seconds in release, minutes in this debug build). The AR and RBF section and the slow one
//! are read back and checked instead (`xtask::pedestrians`'s check module): rebuilt from
//! their figures and the fast rows measured now they must be the committed text (so the
//! verdict follows from the figures), and each average must be its benchmarks' mean. A copy
//! with one figure altered must fail.

use xtask::pedestrians as ped;
use xtask::sections::with_cell;

#[test]
fn docs_pedestrians_md_its_picture_and_the_replay_are_up_to_date() {
    let root = xtask::workspace_root();
    let data = ped::load().expect("data/eth-ucy is in the repository");
    let current = std::fs::read_to_string(root.join(ped::PEDESTRIANS_PATH)).unwrap_or_default();
    let (fast, rows) = ped::fast_markdown(&data, &|_| {});
    let files =
        ped::files_keeping_with(&data, &fast, &current, false).expect("the crossings' records");
    for (file, text) in files {
        let on_disk = std::fs::read_to_string(root.join(&file)).unwrap_or_default();
        assert!(
            xtask::fresh::same_at_printed_precision(&on_disk, &text),
            "{file} is stale: run `cargo xtask pedestrians --quick` (or `cargo xtask pedestrians`) and commit"
        );
    }
    let problems = ped::kept_problems(&current, &rows);
    assert!(
        problems.is_empty(),
        "{}'s AR and RBF or slow section does not hold together; run `cargo xtask pedestrians`:\n{problems}",
        ped::PEDESTRIANS_PATH
    );
    a_copy_with_a_figure_altered_fails(&current, &rows);
}

/// Each alteration of the committed file's kept sections must be caught.
fn a_copy_with_a_figure_altered_fails(current: &str, rows: &[ped::Row]) {
    let (medium, slow) = (ped::medium_section(current), ped::slow_section(current));
    let in_medium = |cell, to: &'static str| {
        with_cell(&medium, cell, move |_| to.into())
            .map(|m| current.replacen(medium.trim(), m.trim(), 1))
    };
    let in_slow = |cell, to: &'static str| {
        with_cell(&slow, cell, move |_| to.into())
            .map(|s| current.replacen(slow.trim(), s.trim(), 1))
    };
    let verdict = slow
        .lines()
        .find(|l| l.starts_with("Averages over the five benchmarks"))
        .expect("a verdict");
    let named = verdict.replacen("Lowest ADE: ", "Lowest ADE: ca (positions) and ", 1);
    // Rows of the AR and RBF table: ar positions, ar increments, rbf time positions, ...;
    // cells: method, five benchmarks, average, median.
    let altered = [
        (
            "an RBF benchmark's score",
            in_medium((0, 2, 1), "2.596 / 3.725"),
        ),
        (
            "an AR average",
            in_medium((0, 0, 6), "**2.5e125 / 9.0e126**"),
        ),
        (
            "an RBF average to n/a",
            in_medium((0, 6, 6), "**n/a / 1.409**"),
        ),
        ("a BP average", in_slow((0, 4, 6), "**0.470 / 1.208**")),
        (
            "a BP benchmark's score",
            in_slow((0, 7, 3), "0.844 / 1.340"),
        ),
        (
            "a fit time's method",
            in_slow((1, 29, 0), "bp (window 4, increments)"),
        ),
        ("a negative fit time", in_slow((1, 0, 1), "-0.3")),
        ("the verdict", Some(current.replacen(verdict, &named, 1))),
        (
            "the stated network",
            Some(current.replacen(
                "(r-6-6-1, trainlm, seed 1)",
                "(r-6-6-1, trainlm, seed 2)",
                1,
            )),
        ),
    ];
    for (what, text) in altered {
        let text = text.unwrap_or_else(|| panic!("{what}: no such cell to alter"));
        assert_ne!(text, current, "{what}: nothing altered");
        let problems = ped::kept_problems(&text, rows);
        assert!(!problems.is_empty(), "{what} altered, and the check passes");
    }
}

/// The committed replay was once a run of an older loop, without the receding mode's plan; the
/// default loop plans every round there, and the replay must show it.
#[test]
fn the_crossing_replay_shows_the_receding_plan() {
    let root = xtask::workspace_root();
    let html = std::fs::read_to_string(root.join(xtask::crowds::REPLAY_PATH)).unwrap();
    let planned = html.matches("\"pl\":[").count();
    let rounds = html.matches("\"xt\":[").count();
    assert!(rounds > 10, "the replay has {rounds} rounds");
    assert!(
        planned * 2 > rounds,
        "{planned} of {rounds} rounds show a plan"
    );
}
