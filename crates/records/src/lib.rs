//! Run records: the one format every benchmark run of ppide is kept in, so that a batch can
//! be split into shards on a cluster, merged back, and its tables rebuilt and checked from the
//! runs themselves (docs/cluster.md).
//!
//! A record file is JSON lines: a [`Header`] naming the whole setup (for `ppide bench`, a
//! [`BenchSetup`]), the build's commit and which [`Shard`] of the batch the file is; then one
//! line per run, a [`Record`]: its key (the scene's seed), the [`ppide_trace::RunReport`]
//! fields, and the reference's verdict when asked for. [`merge`] puts the shards of a batch
//! back together and refuses, with a [`RecordError`] naming the file and line, a missing
//! shard, a duplicated run, shards of two setups or two builds, and a truncated line. Every
//! field but the [`TIMING_FIELDS`] is an outcome: the same run gives the same outcome
//! whichever shard computes it.
//!
//! ```
//! use ppide_records::{BenchSetup, Header, Keys, Shard, merge};
//!
//! let setup = BenchSetup::new(4, 14, 2);
//! let header = |index, first| Header {
//!     records: ppide_records::FORMAT,
//!     kind: "bench".into(),
//!     key: "seed".into(),
//!     setup: serde_json::to_value(&setup).unwrap(),
//!     planners: vec!["ppide".into()],
//!     commit: "abc".into(),
//!     shard: Shard { index, count: 2 },
//!     keys: Keys::Range { first, count: 1 },
//! };
//! // A header alone is a shard with a run missing.
//! let files = [("a.jsonl".to_string(), header(1, 1).line())];
//! let e = merge(&files).unwrap_err();
//! assert_eq!(e.to_string(), "a.jsonl:2: missing run: ppide seed 1 (the file ends after 0 runs: cut short?)");
//! assert_eq!("2/4".parse::<Shard>().unwrap().range(1, 10), (3, 3));
//! ```
//!
//! Reads bytes the caller hands it (gzip or plain); does no IO.

mod format;
mod merge;
mod setup;
mod shard;
mod summary;

pub use format::{
    FORMAT, Header, Keys, LineError, MAX_RECORD_BYTES, Record, TIMING_FIELDS, TextError,
    YARDSTICK_FIELDS, gzip, is_gzip, outcome_fields, text,
};
pub use merge::{RecordError, Records, merge, merge_all};
pub use setup::BenchSetup;
pub use shard::{BadShard, MAX_SHARDS, Shard};
pub use summary::{TABLE3_HEADER, or_na, pct, table3_row};
