//! The libraries winit opens at run time (dlopen), checked before a window is made. Without
//! one, winit panics deep inside xkbcommon-dl; with this check `blinn view` names the
//! library and the Debian package that has it, and exits 1.

use crate::error::{Error, Result};
use std::ffi::{CStr, CString};

/// (library, Debian 12 package) for winit's X11 backend.
pub const X11: &[(&str, &str)] = &[
    ("libX11.so.6", "libx11-6"),
    ("libX11-xcb.so.1", "libx11-xcb1"),
    ("libxcb.so.1", "libxcb1"),
    ("libXcursor.so.1", "libxcursor1"),
    ("libXi.so.6", "libxi6"),
    ("libxkbcommon.so.0", "libxkbcommon0"),
    ("libxkbcommon-x11.so.0", "libxkbcommon-x11-0"),
];

/// The same for the Wayland backend.
pub const WAYLAND: &[(&str, &str)] =
    &[("libwayland-client.so.0", "libwayland-client0"), ("libxkbcommon.so.0", "libxkbcommon0")];

/// Why `library` cannot be loaded, or None when it can.
pub fn load_error(library: &str) -> Option<String> {
    let name = CString::new(library).ok()?;
    // SAFETY: dlopen with a valid C string; the handle is closed at once. Loading runs the
    // library's initialisers, which these X11/Wayland client libraries keep trivial.
    unsafe {
        let handle = libc::dlopen(name.as_ptr(), libc::RTLD_LAZY | libc::RTLD_LOCAL);
        if handle.is_null() {
            let reason = libc::dlerror();
            return Some(if reason.is_null() {
                "not found".into()
            } else {
                CStr::from_ptr(reason).to_string_lossy().into_owned()
            });
        }
        libc::dlclose(handle);
    }
    None
}

/// Fails with every library of `needed` that does not load, and its package.
pub fn check(needed: &[(&str, &str)], backend: &str) -> Result<()> {
    let missing: Vec<String> = needed
        .iter()
        .filter_map(|(lib, package)| load_error(lib).map(|why| format!("{lib} (Debian: {package}): {why}")))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(Error::Unsupported(format!(
        "blinn view cannot open a window ({backend}): {}; `scripts/install-deps view` installs them",
        missing.join("; ")
    )))
}

/// The check for the backend winit will pick: Wayland where WAYLAND_DISPLAY is set, else X11.
pub fn check_for_display() -> Result<()> {
    if std::env::var_os("WAYLAND_DISPLAY").is_some() {
        check(WAYLAND, "Wayland")
    } else {
        check(X11, "X11")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_library_is_named_with_its_package() {
        let err = check(&[("libc.so.6", "libc6"), ("libblinn-no-such.so.0", "blinn-none")], "X11").unwrap_err();
        let message = err.to_string();
        assert!(message.contains("libblinn-no-such.so.0 (Debian: blinn-none)"), "{message}");
        assert!(!message.contains("libc.so.6"), "{message}");
        assert_eq!(err.exit_code(), 1);
        assert!(check(&[("libc.so.6", "libc6")], "X11").is_ok());
    }
}
