//! The error of one broken element of a glTF file, shared by every reader of the file.

/// The element it concerns and why, e.g. ("buffers[1]", "cannot read 'a.bin': ...").
pub type ElementError = (String, String);
