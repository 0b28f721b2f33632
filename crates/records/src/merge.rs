//! Reading record files and merging the shards of a batch: every run exactly once, every
//! shard there, one setup and one build, or an error naming the file and line.

use crate::format::{FORMAT, Header, Keys, Record};
use crate::shard::Shard;
use serde_json::Value;
use std::collections::HashMap;
use std::fmt;

/// Why record files cannot be merged: the file, the line (1-based) when one is to blame, and
/// what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordError {
    /// The file's name as given.
    pub file: String,
    /// The line, from 1.
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for RecordError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{line}: {}", self.file, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for RecordError {}

/// A whole batch: its header (as one shard holding every key) and every run, ordered by the
/// header's planners, then by key.
#[derive(Debug, Clone, PartialEq)]
pub struct Records {
    /// The batch's header, `shard` 1/1.
    pub header: Header,
    /// Its runs.
    pub runs: Vec<Record>,
}

impl Records {
    /// The batch as one record file's text.
    pub fn text(&self) -> String {
        let mut out = self.header.line();
        out.push('\n');
        for r in &self.runs {
            out.push_str(&r.line());
            out.push('\n');
        }
        out
    }

    /// The runs of one planner, by key.
    pub fn of(&self, planner: &str) -> Vec<&Record> {
        self.runs.iter().filter(|r| r.planner == planner).collect()
    }
}

/// One file, read and checked against its own header.
struct File {
    name: String,
    header: Header,
    /// Runs with their line numbers.
    runs: Vec<(usize, Record)>,
}

fn error(file: &str, line: Option<usize>, message: impl Into<String>) -> RecordError {
    RecordError {
        file: file.to_string(),
        line,
        message: message.into(),
    }
}

/// Reads one record file: its header, and every run in it exactly once, each a key it
/// promises and a planner it names, none missing.
fn read(name: &str, text: &str) -> Result<File, RecordError> {
    let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l));
    let (_, first) = lines
        .next()
        .ok_or_else(|| error(name, None, "empty: no header line"))?;
    let header: Header = serde_json::from_str(first).map_err(|e| {
        error(
            name,
            Some(1),
            format!(
                "not a records header ({e}): the first line names the setup, as `ppide bench \
                 --jsonl` and `--out` write it"
            ),
        )
    })?;
    if header.records != FORMAT {
        return Err(error(
            name,
            Some(1),
            format!(
                "records format {}, this build reads {FORMAT}",
                header.records
            ),
        ));
    }
    let mut runs = Vec::new();
    let mut seen: HashMap<(String, u64), usize> = HashMap::new();
    for (n, line) in lines {
        let r =
            Record::parse(line, &header.key).map_err(|e| error(name, Some(n), e.to_string()))?;
        let at = |m: String| error(name, Some(n), m);
        if !header.planners.contains(&r.planner) {
            return Err(at(format!(
                "planner `{}` is not one of the header's {:?}",
                r.planner, header.planners
            )));
        }
        if !header.keys.contains(r.key) {
            return Err(at(format!(
                "{} {} is not in shard {} ({})",
                header.key,
                r.key,
                header.shard,
                header.keys.describe(&header.key)
            )));
        }
        if let Some(m) = seen.insert((r.planner.clone(), r.key), n) {
            return Err(at(format!(
                "duplicate run: {} {} {} (also line {m})",
                r.planner, header.key, r.key
            )));
        }
        runs.push((n, r));
    }
    for p in &header.planners {
        for k in header.keys.to_vec() {
            if !seen.contains_key(&(p.clone(), k)) {
                return Err(error(
                    name,
                    Some(runs.len() + 2),
                    format!(
                        "missing run: {p} {} {k} (the file ends after {} runs: cut short?)",
                        header.key,
                        runs.len()
                    ),
                ));
            }
        }
    }
    Ok(File {
        name: name.to_string(),
        header,
        runs,
    })
}

/// The first place two JSON values differ, as a path and both values.
fn difference(a: &Value, b: &Value, path: &str) -> Option<(String, String, String)> {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                let p = format!("{path}.{k}");
                match y.get(k) {
                    Some(w) => {
                        if let Some(d) = difference(v, w, &p) {
                            return Some(d);
                        }
                    }
                    None => return Some((p, v.to_string(), "absent".to_string())),
                }
            }
            y.keys().find(|k| !x.contains_key(*k)).map(|k| {
                (
                    format!("{path}.{k}"),
                    "absent".to_string(),
                    y[k].to_string(),
                )
            })
        }
        _ if a == b => None,
        _ => Some((path.to_string(), a.to_string(), b.to_string())),
    }
}

/// What makes two files parts of one batch (everything but the shard index and its keys).
fn same_batch(a: &Header, b: &Header) -> Option<(String, String, String)> {
    let identity = |h: &Header| {
        serde_json::json!({
            "kind": h.kind, "key": h.key, "setup": h.setup, "planners": h.planners,
        })
    };
    difference(&identity(a), &identity(b), "header")
}

/// Merges the shards of one batch, in any order.
pub fn merge(files: &[(String, String)]) -> Result<Records, RecordError> {
    let parsed: Vec<File> = files
        .iter()
        .map(|(name, text)| read(name, text))
        .collect::<Result<_, _>>()?;
    let Some(first) = parsed.first() else {
        return Err(error("(no files)", None, "nothing to merge"));
    };
    for f in &parsed[1..] {
        if let Some((path, here, there)) = same_batch(&f.header, &first.header) {
            return Err(error(
                &f.name,
                Some(1),
                format!(
                    "a different setup from {}'s: `{path}` is {here} here, {there} there",
                    first.name
                ),
            ));
        }
    }
    merge_batch(parsed)
}

/// Merges files read as one batch: one build, every shard exactly once.
fn merge_batch(files: Vec<File>) -> Result<Records, RecordError> {
    let first = &files[0];
    let count = first.header.shard.count;
    let mut by_index: HashMap<u64, &str> = HashMap::new();
    for f in &files {
        let h = &f.header;
        if h.commit != first.header.commit {
            return Err(error(
                &f.name,
                Some(1),
                format!(
                    "built from commit {}, {} from {}: rerun the shards with one build",
                    h.commit, first.name, first.header.commit
                ),
            ));
        }
        if h.shard.count != count {
            return Err(error(
                &f.name,
                Some(1),
                format!(
                    "shard {} of a split into {}, {} is of a split into {count}",
                    h.shard, h.shard.count, first.name
                ),
            ));
        }
        if let Some(other) = by_index.insert(h.shard.index, &f.name) {
            return Err(error(
                &f.name,
                Some(1),
                format!("shard {} again (also {other}): duplicate runs", h.shard),
            ));
        }
    }
    if let Some(k) = (1..=count).find(|k| !by_index.contains_key(k)) {
        let given = {
            let mut v: Vec<u64> = by_index.keys().copied().collect();
            v.sort_unstable();
            v
        };
        return Err(error(
            &first.name,
            None,
            format!(
                "shard {} is missing from this batch (shards given: {given:?}): run it and \
                 merge again",
                Shard { index: k, count }
            ),
        ));
    }
    let mut header = first.header.clone();
    let mut seen: HashMap<(String, u64), (&str, usize)> = HashMap::new();
    let mut runs = Vec::new();
    for f in &files {
        for (n, r) in &f.runs {
            if let Some((other, m)) = seen.insert((r.planner.clone(), r.key), (&f.name, *n)) {
                return Err(error(
                    &f.name,
                    Some(*n),
                    format!(
                        "duplicate run: {} {} {} (also {other}:{m})",
                        r.planner, header.key, r.key
                    ),
                ));
            }
            runs.push(r.clone());
        }
    }
    let order = |p: &str| header.planners.iter().position(|q| q == p);
    runs.sort_by_key(|r| (order(&r.planner), r.key));
    let mut keys: Vec<u64> = files.iter().flat_map(|f| f.header.keys.to_vec()).collect();
    keys.sort_unstable();
    header.shard = Shard::WHOLE;
    header.keys = Keys::from_sorted(keys);
    Ok(Records { header, runs })
}

/// Groups record files into their batches and merges each (a directory of many batches'
/// shards); batches in the order their first file comes.
pub fn merge_all(files: &[(String, String)]) -> Result<Vec<Records>, RecordError> {
    let mut groups: Vec<Vec<File>> = Vec::new();
    for (name, text) in files {
        let f = read(name, text)?;
        match groups
            .iter_mut()
            .find(|g| same_batch(&g[0].header, &f.header).is_none())
        {
            Some(g) => g.push(f),
            None => groups.push(vec![f]),
        }
    }
    groups.into_iter().map(merge_batch).collect()
}
