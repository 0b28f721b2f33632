//! A stale docs/crowdnav.md fails `cargo test`: its setup and smoke table must be what `cargo
//! xtask crowdnav` writes (the full table, whose wall times are measured, is kept as it is).

#[test]
fn docs_crowdnav_md_is_up_to_date() {
    use xtask::crowdnav as cn;
    let current = std::fs::read_to_string(xtask::workspace_root().join(cn::CROWDNAV_PATH))
        .unwrap_or_default();
    let fresh = cn::FULL_SECTION.assemble(&cn::fast_markdown(), &cn::FULL_SECTION.of(&current));
    assert!(
        xtask::fresh::same_at_printed_precision(&current, &fresh),
        "{} is stale: run `cargo xtask crowdnav --quick` (or `cargo xtask crowdnav`) and commit",
        cn::CROWDNAV_PATH
    );
    assert!(
        !cn::FULL_SECTION.of(&current).trim().is_empty(),
        "{} lacks its full table: run `cargo xtask crowdnav`",
        cn::CROWDNAV_PATH
    );
}
