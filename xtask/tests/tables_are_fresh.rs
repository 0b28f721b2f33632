//! Stale tables fail `cargo test`: docs/tables.md and its pictures must be what `cargo xtask
//! tables` writes: the fast sections computed now (numbers at their printed precision), the
//! full section built from the committed records (data/records/tables/) byte for byte, so a
//! hand edit between the markers fails too.

#[test]
fn docs_tables_md_is_what_the_code_and_the_records_give() {
    let root = xtask::workspace_root();
    let (set, scale) = xtask::committed_records(&root).expect("the committed records");
    let (fresh, _) = xtask::tables_files(&set, scale).expect("every batch has its records");
    let current = std::fs::read_to_string(root.join(xtask::TABLES_PATH)).unwrap_or_default();
    assert!(
        xtask::fresh::same_at_printed_precision(&current, &fresh),
        "{} is stale: run `cargo xtask tables --quick` and commit",
        xtask::TABLES_PATH
    );
    assert_eq!(
        xtask::TABLES_FULL.of(&current),
        xtask::TABLES_FULL.of(&fresh),
        "the full section of {} is not what the records give: run `cargo xtask tables --quick`",
        xtask::TABLES_PATH
    );
}

#[test]
fn docs_images_are_up_to_date() {
    let root = xtask::workspace_root();
    let (set, scale) = xtask::committed_records(&root).expect("the committed records");
    let (_, files) = xtask::tables_files(&set, scale).expect("every batch has its records");
    for (file, text) in files {
        let current = std::fs::read_to_string(root.join(&file)).unwrap_or_default();
        assert!(
            xtask::fresh::same_at_printed_precision(&current, &text),
            "{file} is stale: run `cargo xtask tables --quick` and commit"
        );
    }
}
