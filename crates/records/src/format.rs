//! The record file: a header line naming the whole setup, then one JSON line per run.

use crate::shard::Shard;
use ppide_trace::RunReport;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::fmt;
use std::io::Read;

/// The format version, the header's `records` field. A reader refuses any other.
pub const FORMAT: u32 = 1;

/// The fields of a run line that are measured compute times: they differ between two runs of
/// the same scene and are exempt when runs are compared. Every other field is an outcome and
/// must be identical whichever shard, machine or run computes it.
pub const TIMING_FIELDS: [&str; 7] = [
    "plan_micros",
    "plan_micros_median",
    "round_micros_median",
    "round_micros_max",
    "round_micros_p99",
    "predict_micros",
    "reference_micros",
];

/// Fields a run line may carry besides its key and the [`RunReport`]: the space-time
/// reference's verdict on the scene (`ppide bench --reference`).
pub const YARDSTICK_FIELDS: [&str; 4] = [
    "reference_time",
    "avoidable",
    "reference_micros",
    "reference_failure",
];

/// The most bytes a record file may decompress to (1 GiB); the full tables' records are about
/// 30 MB.
pub const MAX_RECORD_BYTES: u64 = 1 << 30;

/// The keys of the runs a file holds: a range of seeds, or a list (the crossings of a
/// recording, some of which may not exist).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Keys {
    /// `count` keys from `first`.
    Range {
        /// The first key.
        first: u64,
        /// How many.
        count: u64,
    },
    /// These keys, ascending.
    List(Vec<u64>),
}

impl Keys {
    /// Whether `key` is one of them.
    pub fn contains(&self, key: u64) -> bool {
        match self {
            Keys::Range { first, count } => key >= *first && key - first < *count,
            Keys::List(keys) => keys.binary_search(&key).is_ok(),
        }
    }

    /// The keys, ascending.
    pub fn to_vec(&self) -> Vec<u64> {
        match self {
            Keys::Range { first, count } => (*first..first + count).collect(),
            Keys::List(keys) => keys.clone(),
        }
    }

    /// Sorted keys as a range when they are contiguous, else as a list.
    pub fn from_sorted(keys: Vec<u64>) -> Keys {
        let contiguous = keys.windows(2).all(|w| w[1] == w[0] + 1);
        match (contiguous, keys.first()) {
            (true, Some(&first)) => Keys::Range {
                first,
                count: keys.len() as u64,
            },
            _ => Keys::List(keys),
        }
    }

    /// "seeds 26..50" (inclusive), or the list.
    pub fn describe(&self, key: &str) -> String {
        match self {
            Keys::Range { first, count: 0 } => format!("no {key} from {first}"),
            Keys::Range { first, count } => format!("{key}s {first}..{}", first + count - 1),
            Keys::List(keys) => format!("{key}s {keys:?}"),
        }
    }
}

/// The first line of every record file: what was run, by which build, and which part of it
/// the file holds. Files of one batch differ only in `shard` and `keys`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// The format version ([`FORMAT`]); its presence marks the line as a header.
    pub records: u32,
    /// What kind of runs: `bench` (`ppide bench` on generated scenes) or another benchmark's
    /// name (`crossings`).
    pub kind: String,
    /// The field of each line that names its run: `seed` for generated scenes.
    pub key: String,
    /// The whole batch's setup, every setting that decides a run's outcome (for `bench`, a
    /// [`crate::BenchSetup`]).
    pub setup: Value,
    /// The labels (the `planner` field) of the lines each key has, in the order they are
    /// written.
    pub planners: Vec<String>,
    /// The git commit the binary was built from (`+dirty` when the code differed from it,
    /// `unknown` outside a git checkout).
    pub commit: String,
    /// Which part of the batch this file is.
    pub shard: Shard,
    /// The keys of this file's runs.
    pub keys: Keys,
}

impl Header {
    /// The header as its line.
    pub fn line(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// One run's line.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Its key (the seed of a generated scene).
    pub key: u64,
    /// Its `planner` field.
    pub planner: String,
    /// The line's fields, as read (keys sorted, as serde_json writes them).
    pub fields: Map<String, Value>,
    /// The run report among them.
    pub report: RunReport,
}

/// What is wrong with one run line, without the file and line (the caller adds them).
#[derive(Debug)]
pub enum LineError {
    /// Not JSON (a line cut short, most often).
    Malformed(serde_json::Error),
    /// JSON, but not an object.
    NotAnObject,
    /// The key field is missing or not an unsigned integer.
    NoKey(String),
    /// The fields are not a run report.
    NotAReport(serde_json::Error),
}

impl fmt::Display for LineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LineError::Malformed(e) => write!(f, "truncated or malformed record: {e}"),
            LineError::NotAnObject => f.write_str("a record must be a JSON object"),
            LineError::NoKey(key) => write!(f, "no `{key}` (an unsigned integer)"),
            LineError::NotAReport(e) => write!(f, "record: {e}"),
        }
    }
}

impl std::error::Error for LineError {}

/// Why a record file's bytes are not its text.
#[derive(Debug)]
pub enum TextError {
    /// Not UTF-8 (after decompression).
    NotUtf8(std::string::FromUtf8Error),
    /// Gzip that does not decompress.
    BrokenGzip(std::io::Error),
    /// Gzip that decompresses to more than [`MAX_RECORD_BYTES`].
    TooLarge,
}

impl fmt::Display for TextError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TextError::NotUtf8(e) => write!(f, "not UTF-8: {e}"),
            TextError::BrokenGzip(e) => write!(f, "broken gzip: {e}"),
            TextError::TooLarge => write!(f, "decompresses to more than {MAX_RECORD_BYTES} bytes"),
        }
    }
}

impl std::error::Error for TextError {}

impl Record {
    /// A line's record; `key` names its key field.
    pub fn parse(line: &str, key: &str) -> Result<Record, LineError> {
        let value: Value = serde_json::from_str(line).map_err(LineError::Malformed)?;
        let Value::Object(fields) = value else {
            return Err(LineError::NotAnObject);
        };
        Record::from_fields(fields, key)
    }

    /// A record from a line's fields.
    pub fn from_fields(fields: Map<String, Value>, key: &str) -> Result<Record, LineError> {
        let k = fields
            .get(key)
            .and_then(Value::as_u64)
            .ok_or_else(|| LineError::NoKey(key.to_string()))?;
        let mut report = fields.clone();
        report.remove(key);
        for f in YARDSTICK_FIELDS {
            report.remove(f);
        }
        let report: RunReport =
            serde_json::from_value(Value::Object(report)).map_err(LineError::NotAReport)?;
        Ok(Record {
            key: k,
            planner: report.setup.planner.clone(),
            fields,
            report,
        })
    }

    /// The line as written.
    pub fn line(&self) -> String {
        serde_json::to_string(&self.fields).unwrap_or_default()
    }

    /// The outcome fields: every field but [`TIMING_FIELDS`].
    pub fn outcome(&self) -> Map<String, Value> {
        outcome_fields(&self.fields)
    }
}

/// A line's fields without the [`TIMING_FIELDS`].
pub fn outcome_fields(fields: &Map<String, Value>) -> Map<String, Value> {
    let mut out = fields.clone();
    for f in TIMING_FIELDS {
        out.remove(f);
    }
    out
}

/// Whether bytes are gzip (its magic number).
pub fn is_gzip(bytes: &[u8]) -> bool {
    bytes.starts_with(&[0x1f, 0x8b])
}

/// A record file's text: gunzipped if it is gzip (at most [`MAX_RECORD_BYTES`]), UTF-8.
pub fn text(bytes: &[u8]) -> Result<String, TextError> {
    if !is_gzip(bytes) {
        return String::from_utf8(bytes.to_vec()).map_err(TextError::NotUtf8);
    }
    let mut out = Vec::new();
    flate2::read::GzDecoder::new(bytes)
        .take(MAX_RECORD_BYTES + 1)
        .read_to_end(&mut out)
        .map_err(TextError::BrokenGzip)?;
    if out.len() as u64 > MAX_RECORD_BYTES {
        return Err(TextError::TooLarge);
    }
    String::from_utf8(out).map_err(TextError::NotUtf8)
}

/// Text gzipped, the same bytes for the same text (no time stamp, no file name).
pub fn gzip(text: &str) -> Vec<u8> {
    use std::io::Write;
    let mut encoder = flate2::GzBuilder::new()
        .mtime(0)
        .write(Vec::new(), flate2::Compression::best());
    // Writing into a Vec cannot fail.
    let _ = encoder.write_all(text.as_bytes());
    encoder.finish().unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_describe_contain_and_compact() {
        let r = Keys::Range {
            first: 26,
            count: 25,
        };
        assert!(r.contains(26) && r.contains(50) && !r.contains(51) && !r.contains(25));
        assert_eq!(r.describe("seed"), "seeds 26..50");
        assert_eq!(
            Keys::from_sorted(vec![3, 4, 5]),
            Keys::Range { first: 3, count: 3 }
        );
        assert_eq!(Keys::from_sorted(vec![0, 2]), Keys::List(vec![0, 2]));
        assert!(Keys::List(vec![0, 2]).contains(2) && !Keys::List(vec![0, 2]).contains(1));
    }

    #[test]
    fn gzip_round_trips_and_is_deterministic() {
        let text = "{\"records\":1}\n{\"seed\":1}\n";
        let a = gzip(text);
        assert!(is_gzip(&a));
        assert_eq!(a, gzip(text));
        assert_eq!(super::text(&a).unwrap(), text);
        assert_eq!(super::text(text.as_bytes()).unwrap(), text);
        assert!(super::text(&a[..a.len() / 2]).is_err());
    }
}
