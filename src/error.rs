//! The library's error type. Every failure a user can cause (a bad file, a bad flag value) is
//! `BadInput` or `Usage` and maps to exit code 2; everything else maps to 1.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file the user gave us is wrong: which file, and what is wrong with it.
    #[error("{path}: {reason}")]
    BadInput { path: PathBuf, reason: String },
    /// A flag or argument value that cannot be used.
    #[error("{0}")]
    Usage(String),
    /// No usable Vulkan device or driver, with what to install.
    #[error("{0}")]
    NoDevice(String),
    /// The device lacks something blinn needs.
    #[error("unsupported: {0}")]
    Unsupported(String),
    #[error("out of device memory while allocating {what}: {detail}")]
    OutOfMemory { what: String, detail: String },
    #[error("the Vulkan device was lost during {0}")]
    DeviceLost(String),
    #[error("Vulkan call {call} failed: {result}")]
    Vulkan { call: &'static str, result: ash::vk::Result },
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// The process exit code for this error: 2 for bad input or usage, 1 otherwise.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::BadInput { .. } | Error::Usage(_) => 2,
            _ => 1,
        }
    }

    pub fn bad_input(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::BadInput { path: path.into(), reason: reason.into() }
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), source }
    }
}

/// Attaches the name of the Vulkan call to a raw `vk::Result` error.
pub trait VkContext<T> {
    fn vk(self, call: &'static str) -> Result<T>;
}

impl<T> VkContext<T> for std::result::Result<T, ash::vk::Result> {
    fn vk(self, call: &'static str) -> Result<T> {
        self.map_err(|result| match result {
            ash::vk::Result::ERROR_DEVICE_LOST => Error::DeviceLost(call.to_string()),
            ash::vk::Result::ERROR_OUT_OF_DEVICE_MEMORY | ash::vk::Result::ERROR_OUT_OF_HOST_MEMORY => {
                Error::OutOfMemory { what: call.to_string(), detail: result.to_string() }
            }
            _ => Error::Vulkan { call, result },
        })
    }
}
