//! A stale docs/pedestrians.md fails `cargo test`: its fast part (everything but the AR and RBF
//! section, the BP rows and the fit times, which are kept as they are), its picture and the
//! replay of one crossing must be
//! what `cargo xtask pedestrians` writes, numbers to within one unit in their last printed
//! digit (`xtask::fresh`: the picture's BP predictions go through faer, whose SIMD path
//! depends on the CPU). `cargo xtask pedestrians --check` also checks AR and RBF (seconds in
//! release, minutes in this debug build).

#[test]
fn docs_pedestrians_md_its_picture_and_the_replay_are_up_to_date() {
    use xtask::pedestrians as ped;
    let root = xtask::workspace_root();
    let data = ped::load().expect("data/eth-ucy is in the repository");
    let current = std::fs::read_to_string(root.join(ped::PEDESTRIANS_PATH)).unwrap_or_default();
    for (file, text) in ped::files_keeping(&data, &current, false).expect("the crossings' records")
    {
        let on_disk = std::fs::read_to_string(root.join(&file)).unwrap_or_default();
        assert!(
            xtask::fresh::same_at_printed_precision(&on_disk, &text),
            "{file} is stale: run `cargo xtask pedestrians --quick` (or `cargo xtask pedestrians`) and commit"
        );
    }
    assert!(
        !ped::slow_section(&current).trim().is_empty()
            && !ped::medium_section(&current).trim().is_empty(),
        "{} lacks a section: run `cargo xtask pedestrians`",
        ped::PEDESTRIANS_PATH
    );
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
