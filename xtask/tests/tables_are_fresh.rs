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

/// docs/dynamic.md says the built-in controllers never end a motion before the round does
/// (the harness would hold the robot and count `held_rounds`) and never break the contract:
/// every committed run, the tables' and the crossings', bears it out.
#[test]
fn the_built_in_controllers_never_hold_a_round_nor_break_the_contract_in_the_records() {
    let root = xtask::workspace_root();
    let mut runs = 0;
    for dir in ["data/records/tables", "data/records/crossings"] {
        let mut files: Vec<_> = std::fs::read_dir(root.join(dir))
            .expect("the committed records")
            .map(|e| e.expect("a directory entry").path())
            .collect();
        files.sort();
        for file in files {
            let bytes = std::fs::read(&file).expect("a record file");
            let text = ppide_records::text(&bytes).expect("gzip text");
            // The first line is the batch's header.
            for line in text.lines().skip(1) {
                let run: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
                let name = file.display();
                assert!(run.get("held_rounds").is_none(), "{name}: {line}");
                assert_ne!(run["outcome"], "contract_violation", "{name}: {line}");
                runs += 1;
            }
        }
    }
    assert!(runs > 1000, "only {runs} runs read");
}
