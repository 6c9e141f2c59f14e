//! Errors of the cost-function registry and of table files.

use std::path::PathBuf;

/// A cost function that cannot be built from its name, parameters or table file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CostFnError {
    /// The name is not a known function.
    #[error("unknown cost function `{name}`; known functions: {known}")]
    UnknownFunction {
        /// The name given.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// A parameter the function does not take.
    #[error("cost function `{function}` has no parameter `{key}`; it takes: {accepted}")]
    UnknownParameter {
        /// The function.
        function: &'static str,
        /// The parameter given.
        key: String,
        /// The parameters it takes (or "none").
        accepted: String,
    },
    /// A parameter with a bad or missing value.
    #[error(
        "cost function `{function}`: parameter `{key}` = `{value}` is invalid: expected {expected}"
    )]
    BadParameter {
        /// The function.
        function: &'static str,
        /// The parameter.
        key: String,
        /// The value given, as written.
        value: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A table file that cannot be read.
    #[error("cost table {}: {source}", path.display())]
    TableIo {
        /// The file.
        path: PathBuf,
        /// The reading error.
        source: std::io::Error,
    },
    /// A table file with a bad line (line 0: the file as a whole).
    #[error("cost table {}{}: {message}", path.display(), if *line > 0 { format!(", line {line}") } else { String::new() })]
    Table {
        /// The file.
        path: PathBuf,
        /// The line, from 1 (0 for the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
}
