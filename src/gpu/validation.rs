//! The debug messenger: prints validation messages and counts errors and warnings, so that
//! tests can fail on any of them.

use ash::vk;
use std::ffi::CStr;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Mutex;

/// Messages the validation layer (or the loader) reported, by severity.
#[derive(Default)]
pub struct ValidationLog {
    errors: AtomicU32,
    warnings: AtomicU32,
    /// The first messages, kept so that a failing test can show them.
    first_messages: Mutex<Vec<String>>,
}

/// A snapshot of the counts.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ValidationCounts {
    pub errors: u32,
    pub warnings: u32,
    pub first_messages: Vec<String>,
}

impl ValidationCounts {
    pub fn is_clean(&self) -> bool {
        self.errors == 0 && self.warnings == 0
    }
}

const KEPT_MESSAGES: usize = 16;

/// Messages about calls blinn never makes, so another layer in the chain made them: shown,
/// but not counted. RenderDoc 1.24 invalidates mapped ranges that are not multiples of
/// nonCoherentAtomSize while it captures; blinn's host-visible memory is coherent and it
/// never calls vkInvalidateMappedMemoryRanges (a test below keeps that true).
const NOT_OURS: [(&str, &str); 1] = [("VUID-VkMappedMemoryRange-size-01390", "vkInvalidateMappedMemoryRanges")];

fn not_ours(text: &str) -> bool {
    NOT_OURS.iter().any(|(id, call)| text.starts_with(id) && text.contains(call))
}

impl ValidationLog {
    pub fn counts(&self) -> ValidationCounts {
        ValidationCounts {
            errors: self.errors.load(Ordering::SeqCst),
            warnings: self.warnings.load(Ordering::SeqCst),
            first_messages: self.first_messages.lock().map(|m| m.clone()).unwrap_or_default(),
        }
    }

    fn record(&self, severity: vk::DebugUtilsMessageSeverityFlagsEXT, text: String) {
        if not_ours(&text) {
            eprintln!("[vulkan {}, from a call blinn never makes: not counted] {text}", severity_name(severity));
            return;
        }
        let counter =
            if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) { &self.errors } else { &self.warnings };
        counter.fetch_add(1, Ordering::SeqCst);
        eprintln!("[vulkan {}] {text}", severity_name(severity));
        if let Ok(mut kept) = self.first_messages.lock() {
            if kept.len() < KEPT_MESSAGES {
                kept.push(text);
            }
        }
    }
}

fn severity_name(severity: vk::DebugUtilsMessageSeverityFlagsEXT) -> &'static str {
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        "error"
    } else {
        "warning"
    }
}

/// Errors and warnings only: info and verbose messages are not problems.
pub fn messenger_info(log: &ValidationLog) -> vk::DebugUtilsMessengerCreateInfoEXT<'static> {
    vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(on_message))
        .user_data(log as *const ValidationLog as *mut std::ffi::c_void)
}

unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut std::ffi::c_void,
) -> vk::Bool32 {
    // SAFETY: the messenger is created with a pointer to a ValidationLog that lives in a Box
    // owned by the instance wrapper, which destroys the messenger before dropping the Box.
    let log = unsafe { &*(user_data as *const ValidationLog) };
    let text = if data.is_null() {
        String::from("(no message)")
    } else {
        // SAFETY: the layer passes a valid callback-data struct for the duration of the call.
        let data = unsafe { &*data };
        let cstr = |p: *const std::ffi::c_char| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: non-null strings from the layer are NUL-terminated.
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        format!("{} {}", cstr(data.p_message_id_name), cstr(data.p_message))
    };
    log.record(severity, text);
    vk::FALSE
}

#[cfg(test)]
mod tests {
    use super::*;

    /// NOT_OURS is only honest while blinn makes none of those calls.
    #[test]
    fn blinn_never_makes_the_calls_whose_messages_are_not_counted() {
        let mut stack = vec![std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/src"))];
        while let Some(dir) = stack.pop() {
            for entry in std::fs::read_dir(&dir).unwrap().flatten() {
                let path = entry.path();
                if path.is_dir() {
                    stack.push(path);
                } else if path.extension().is_some_and(|e| e == "rs")
                    && path.file_name() != Some("validation.rs".as_ref())
                {
                    let text = std::fs::read_to_string(&path).unwrap();
                    assert!(
                        !text.contains("invalidate_mapped_memory_ranges"),
                        "{} invalidates mapped memory",
                        path.display()
                    );
                }
            }
        }
        assert!(not_ours("VUID-VkMappedMemoryRange-size-01390 Validation Error: vkInvalidateMappedMemoryRanges: Size"));
        assert!(!not_ours("VUID-VkMappedMemoryRange-size-01390 Validation Error: vkFlushMappedMemoryRanges: Size"));
    }
}
