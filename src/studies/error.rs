//! [`StudyError`]: why a study's runner stopped, with the errors of the layers below as they
//! are (their messages and causes unchanged), and what failed in front of them.

use crate::error::InputError;
use std::error::Error;
use std::fmt;

/// Why a study's runner (`dem sweep`, `dem sequence`, `dem phases`, `csf`, `gcf`, `compare`)
/// stopped. The messages name
/// the flags of the commands; [`Error::source`] is the cause's own, so a printed chain says
/// every cause once.
#[derive(Debug)]
pub enum StudyError {
    /// A flag or parameter out of its range, or a directory that holds something else.
    Input(InputError),
    /// A refusal in words (a merge with missing tasks, a damaged record).
    Invalid(String),
    /// A step that failed (`what`), and its cause.
    Because {
        /// What failed.
        what: String,
        /// Why.
        source: Box<dyn Error + Send + Sync>,
    },
    /// An error of a layer below (a model, a file, the task runner), as it is.
    Other(Box<dyn Error + Send + Sync>),
}

impl fmt::Display for StudyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Input(e) => e.fmt(f),
            Self::Invalid(s) => f.write_str(s),
            Self::Because { what, .. } => f.write_str(what),
            Self::Other(e) => e.fmt(f),
        }
    }
}

impl Error for StudyError {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        match self {
            Self::Input(e) => e.source(),
            Self::Invalid(_) => None,
            Self::Because { source, .. } => Some(&**source),
            Self::Other(e) => e.source(),
        }
    }
}

impl From<InputError> for StudyError {
    fn from(e: InputError) -> Self {
        Self::Input(e)
    }
}

impl<E: Error + Send + Sync + 'static> From<crate::sweep::SweepError<E>> for StudyError {
    fn from(e: crate::sweep::SweepError<E>) -> Self {
        Self::Other(Box::new(e))
    }
}

/// Errors of the layers below, kept as they are ([`StudyError::Other`]).
macro_rules! other {
    ($($t:ty),* $(,)?) => {$(
        impl From<$t> for StudyError {
            fn from(e: $t) -> Self {
                Self::Other(Box::new(e))
            }
        }
    )*};
}

other!(
    crate::io::OutputError,
    super::threads::ThreadsError,
    crate::dem::dynamics::world::DemError,
    crate::dem::solid::sample::SampleError,
    crate::dem::solid::pack::PackError,
    crate::dem::impact::ImpactError,
    crate::dem::sequence::SequenceError,
    super::phases::ReadError,
    super::phases::DrawError,
    super::phases::SummaryError,
    crate::compare::CompareError,
    super::analyze::AnalyzeError,
);

/// `Result` of a study's runner.
pub type Result<T, E = StudyError> = std::result::Result<T, E>;

/// Says what failed in front of an error (the error stays its cause).
pub trait Because<T> {
    /// `what` failed, because of this error.
    fn because(self, what: impl FnOnce() -> String) -> Result<T>;
}

impl<T, E: Error + Send + Sync + 'static> Because<T> for std::result::Result<T, E> {
    fn because(self, what: impl FnOnce() -> String) -> Result<T> {
        self.map_err(|e| StudyError::Because {
            what: what(),
            source: Box::new(e),
        })
    }
}
