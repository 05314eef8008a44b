//! The error type: the library's status code and its message.

use std::ffi::{c_char, c_int, CStr};
use std::fmt;

use crate::ffi;

/// What kind of failure an [`Error`] is, after the library's status codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorKind {
    /// `EMOLIP_ERR_ARG`: an invalid argument (also: a string with a NUL byte).
    InvalidArgument,
    /// `EMOLIP_ERR_NOMEM`: out of memory.
    OutOfMemory,
    /// `EMOLIP_ERR_IO`: a file cannot be read or written.
    Io,
    /// `EMOLIP_ERR_PARSE`: malformed input.
    Parse,
    /// `EMOLIP_ERR_VERSION`: an unsupported format version.
    Version,
    /// `EMOLIP_ERR_RANGE`: a value out of its range.
    Range,
    /// `EMOLIP_ERR_NOT_FOUND`: no such name.
    NotFound,
    /// `EMOLIP_ERR_STATE`: the call is not allowed in the current state.
    State,
    /// `EMOLIP_ERR_LIMIT`: a documented size limit was exceeded.
    Limit,
    /// `EMOLIP_ERR_BUFFER`: an output buffer is too small.
    Buffer,
    /// A status this version of the crate does not know.
    Other,
}

/// An error reported by the library: its status code and its message (for
/// loaders `"file:line: message"`, for sessions the session's last error).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    status: i32,
    message: String,
}

/// `Result<T, emolip::Error>`.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An error with a status code and a message (the status's own text if empty).
    pub fn new(status: i32, message: impl Into<String>) -> Error {
        let mut message = message.into();
        if message.is_empty() {
            message = status_text(status);
        }
        Error { status, message }
    }

    /// The library's status code (negative).
    pub fn status(&self) -> i32 {
        self.status
    }

    /// The message.
    pub fn message(&self) -> &str {
        &self.message
    }

    /// The kind of failure.
    pub fn kind(&self) -> ErrorKind {
        match self.status {
            ffi::EMOLIP_ERR_ARG => ErrorKind::InvalidArgument,
            ffi::EMOLIP_ERR_NOMEM => ErrorKind::OutOfMemory,
            ffi::EMOLIP_ERR_IO => ErrorKind::Io,
            ffi::EMOLIP_ERR_PARSE => ErrorKind::Parse,
            ffi::EMOLIP_ERR_VERSION => ErrorKind::Version,
            ffi::EMOLIP_ERR_RANGE => ErrorKind::Range,
            ffi::EMOLIP_ERR_NOT_FOUND => ErrorKind::NotFound,
            ffi::EMOLIP_ERR_STATE => ErrorKind::State,
            ffi::EMOLIP_ERR_LIMIT => ErrorKind::Limit,
            ffi::EMOLIP_ERR_BUFFER => ErrorKind::Buffer,
            _ => ErrorKind::Other,
        }
    }

    pub(crate) fn arg(message: impl Into<String>) -> Error {
        Error::new(ffi::EMOLIP_ERR_ARG, message)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

/// The library's English text for a status code.
pub fn status_text(status: i32) -> String {
    // SAFETY: emolip_status_str returns a static, never-NULL string.
    unsafe { text(ffi::emolip_status_str(status as c_int)) }
}

/// A C string owned elsewhere, copied; "" for NULL.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string valid for the call.
pub(crate) unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// The text in a caller buffer a loader wrote into.
pub(crate) fn buffer_text(buf: &[c_char]) -> String {
    let bytes: Vec<u8> = buf
        .iter()
        .take_while(|&&c| c != 0)
        .map(|&c| c as u8)
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

/// OK and the positive signals pass; a negative status becomes an Error.
pub(crate) fn check(status: c_int, message: impl FnOnce() -> String) -> Result<c_int> {
    if status < 0 {
        Err(Error::new(status, message()))
    } else {
        Ok(status)
    }
}
