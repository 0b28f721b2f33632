//! A stale docs/coverage.md fails `cargo test`: its fast section (the kinematic predictors)
//! must be what `cargo xtask coverage` writes, numbers to within one unit in their last
//! printed digit (`xtask::fresh`); the full section (AR, RBF, BP, the tuning) is kept as it is,
//! but must be there.

#[test]
fn docs_coverage_md_is_up_to_date() {
    use xtask::coverage as cov;
    let root = xtask::workspace_root();
    let data = cov::load().expect("data/eth-ucy is in the repository");
    let current = std::fs::read_to_string(root.join(cov::COVERAGE_PATH)).unwrap_or_default();
    let fresh = cov::markdown_keeping_full(&data, &current);
    assert!(
        xtask::fresh::same_at_printed_precision(&current, &fresh),
        "{} is stale: run `cargo xtask coverage --quick` (or `cargo xtask coverage`) and commit",
        cov::COVERAGE_PATH
    );
    assert!(
        !cov::FULL_SECTION.of(&current).trim().is_empty(),
        "{} lacks its full section: run `cargo xtask coverage`",
        cov::COVERAGE_PATH
    );
}
