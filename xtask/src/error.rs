//! Why a chore failed: one error type for every task, printed as its one `xtask: ...` line.

use std::fmt;

/// Why an xtask task failed.
#[derive(Debug)]
pub enum TaskError {
    /// A file, a directory or a named input could not be read, written or understood: what,
    /// and why (an IO, JSON, scenario or record error).
    At {
        /// The file or input, as the message names it.
        what: String,
        /// The cause.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A program could not be started.
    Spawn {
        /// The program.
        program: String,
        /// Why.
        source: std::io::Error,
    },
    /// A run line of the records was refused.
    Record(ppide_records::LineError),
    /// Record files were refused (the file and line are in it).
    Records(ppide_records::RecordError),
    /// What a task found, in words: a program that failed, a stale file, a broken invariant.
    Found(String),
}

impl fmt::Display for TaskError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TaskError::At { what, source } => write!(f, "{what}: {source}"),
            TaskError::Spawn { program, source } => write!(f, "cannot run {program}: {source}"),
            TaskError::Record(e) => write!(f, "{e}"),
            TaskError::Records(e) => write!(f, "{e}"),
            TaskError::Found(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for TaskError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TaskError::At { source, .. } => Some(source.as_ref()),
            TaskError::Spawn { source, .. } => Some(source),
            TaskError::Record(e) => Some(e),
            TaskError::Records(e) => Some(e),
            TaskError::Found(_) => None,
        }
    }
}

impl From<String> for TaskError {
    fn from(message: String) -> TaskError {
        TaskError::Found(message)
    }
}

impl From<ppide_records::LineError> for TaskError {
    fn from(e: ppide_records::LineError) -> TaskError {
        TaskError::Record(e)
    }
}

impl From<ppide_records::RecordError> for TaskError {
    fn from(e: ppide_records::RecordError) -> TaskError {
        TaskError::Records(e)
    }
}

impl From<&str> for TaskError {
    fn from(message: &str) -> TaskError {
        TaskError::Found(message.to_string())
    }
}

/// The error of reading, writing or understanding `what`, for `map_err`.
pub fn at<E: std::error::Error + Send + Sync + 'static>(
    what: impl fmt::Display,
) -> impl FnOnce(E) -> TaskError {
    let what = what.to_string();
    move |e| TaskError::At {
        what,
        source: Box::new(e),
    }
}

/// The error of starting `program`, for `map_err`.
pub fn spawn(program: impl fmt::Display) -> impl FnOnce(std::io::Error) -> TaskError {
    let program = program.to_string();
    move |source| TaskError::Spawn { program, source }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_error_is_one_line_naming_what_failed() {
        let e = std::fs::read("/nonexistent/xtask").map_err(at("/nonexistent/xtask"));
        let e = e.unwrap_err();
        assert!(e.to_string().starts_with("/nonexistent/xtask: "), "{e}");
        assert!(std::error::Error::source(&e).is_some());
        let e = spawn("gnu-parallel")(std::io::Error::from(std::io::ErrorKind::NotFound));
        assert!(
            e.to_string().starts_with("cannot run gnu-parallel: "),
            "{e}"
        );
        let e: TaskError = "docs/tables.md is stale".to_string().into();
        assert_eq!(e.to_string(), "docs/tables.md is stale");
        assert!(!e.to_string().contains('\n'));
    }
}
