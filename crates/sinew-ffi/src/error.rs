//! Status codes and the last error message of the calling thread.

use std::cell::RefCell;
use std::ffi::CString;

/// What a libsinew call returns: `SINEW_STATUS_OK` (0) or why it failed. The
/// message is in `sinew_last_error()` until the next failing call on the
/// same thread.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SinewStatus {
    /// Success.
    Ok = 0,
    /// A required pointer was null.
    NullPointer = 1,
    /// The creature text or file is not a valid creature.
    InvalidCreature = 2,
    /// The program text or file is not a valid program.
    InvalidProgram = 3,
    /// A file could not be read.
    Io = 4,
    /// A caller buffer is too small; the message says how large it must be.
    BufferTooSmall = 5,
    /// An argument is out of range (a negative or non-finite frame time, text that is not UTF-8).
    InvalidArgument = 6,
    /// An internal error was caught before it could cross into C; please report it.
    Panic = 99,
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

/// Records `message` as this thread's last error and returns `status`.
pub fn fail(status: SinewStatus, message: impl Into<String>) -> SinewStatus {
    let text = message.into().replace('\0', " ");
    let c = CString::new(text).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = c);
    status
}

/// A pointer to this thread's last error message (valid until the next failing call).
pub fn last_error_ptr() -> *const std::ffi::c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}
