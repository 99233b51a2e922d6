//! RenderDoc's in-app API (renderdoc_app.h, version 1.6.0), reached through the library that
//! RenderDoc has already put in the process: `renderdoccmd capture` injects it, and its
//! implicit Vulkan layer (ENABLE_VULKAN_RENDERDOC_CAPTURE=1) loads it when the instance is
//! made. blinn never loads RenderDoc itself (dlopen with RTLD_NOLOAD), so without RenderDoc
//! nothing changes.
//!
//! Only the entries blinn calls are typed; the table's layout up to SetCaptureTitle follows
//! the header's order, which RenderDoc keeps stable across versions.

use std::ffi::{c_char, c_int, c_void, CStr, CString};

const API_VERSION_1_6_0: c_int = 10600;
/// eRENDERDOC_Option_DebugOutputMute: 1 hides the API's debug messages (validation) from
/// the application while capturing. blinn wants them.
const OPTION_DEBUG_OUTPUT_MUTE: u32 = 11;

type DevicePointer = *mut c_void;
type WindowHandle = *mut c_void;
type Unused = *const c_void;

#[repr(C)]
struct ApiTable {
    get_api_version: unsafe extern "C" fn(*mut c_int, *mut c_int, *mut c_int),
    set_capture_option_u32: unsafe extern "C" fn(u32, u32) -> c_int,
    set_capture_option_f32: Unused,
    get_capture_option_u32: unsafe extern "C" fn(u32) -> u32,
    get_capture_option_f32: Unused,
    set_focus_toggle_keys: Unused,
    set_capture_keys: Unused,
    get_overlay_bits: Unused,
    mask_overlay_bits: Unused,
    remove_hooks: Unused,
    unload_crash_handler: Unused,
    set_capture_file_path_template: Unused,
    get_capture_file_path_template: Unused,
    get_num_captures: unsafe extern "C" fn() -> u32,
    get_capture: unsafe extern "C" fn(u32, *mut c_char, *mut u32, *mut u64) -> u32,
    trigger_capture: Unused,
    is_target_control_connected: Unused,
    launch_replay_ui: Unused,
    set_active_window: Unused,
    start_frame_capture: unsafe extern "C" fn(DevicePointer, WindowHandle),
    is_frame_capturing: unsafe extern "C" fn() -> u32,
    end_frame_capture: unsafe extern "C" fn(DevicePointer, WindowHandle) -> u32,
    trigger_multi_frame_capture: Unused,
    set_capture_file_comments: Unused,
    discard_frame_capture: Unused,
    show_replay_ui: Unused,
    set_capture_title: unsafe extern "C" fn(*const c_char),
}

type GetApi = unsafe extern "C" fn(c_int, *mut *mut c_void) -> c_int;

/// RenderDoc, attached to this process.
pub struct RenderDoc {
    api: &'static ApiTable,
    pub version: (i32, i32, i32),
}

/// How to attach RenderDoc, for the error when it is not.
pub const HOW_TO_ATTACH: &str = "RenderDoc is not attached to this process. Run blinn under it: \
`renderdoccmd capture -w -c CAPTURE blinn render SCENE --renderdoc` (Debian: apt install renderdoccmd), \
or enable its Vulkan layer with ENABLE_VULKAN_RENDERDOC_CAPTURE=1 while RenderDoc's UI injects into blinn";

impl RenderDoc {
    /// The API of the RenderDoc library already in the process, or None. Call after the
    /// Vulkan instance exists: RenderDoc's implicit layer loads the library then.
    pub fn attached() -> Option<RenderDoc> {
        for name in [c"librenderdoc.so", c"librenderdoc.so.1"] {
            // SAFETY: RTLD_NOLOAD only returns a library already loaded; the handle is kept
            // for the life of the process (never dlclosed), so the table stays valid.
            let handle = unsafe { libc::dlopen(name.as_ptr(), libc::RTLD_NOW | libc::RTLD_NOLOAD) };
            if handle.is_null() {
                continue;
            }
            // SAFETY: a symbol lookup in a valid handle.
            let symbol = unsafe { libc::dlsym(handle, c"RENDERDOC_GetAPI".as_ptr()) };
            if symbol.is_null() {
                continue;
            }
            // SAFETY: RENDERDOC_GetAPI has this signature in every RenderDoc since 1.0.
            let get_api: GetApi = unsafe { std::mem::transmute::<*mut c_void, GetApi>(symbol) };
            let mut table: *mut c_void = std::ptr::null_mut();
            // SAFETY: RenderDoc fills `table` with a static table of at least the asked
            // version, or returns 0.
            if unsafe { get_api(API_VERSION_1_6_0, &mut table) } != 1 || table.is_null() {
                continue;
            }
            // SAFETY: a 1.6.0 table, which lives as long as the library.
            let api: &'static ApiTable = unsafe { &*(table as *const ApiTable) };
            let (mut major, mut minor, mut patch) = (0, 0, 0);
            // SAFETY: plain out-parameters.
            unsafe { (api.get_api_version)(&mut major, &mut minor, &mut patch) };
            return Some(RenderDoc { api, version: (major, minor, patch) });
        }
        None
    }

    /// Keeps validation messages visible to blinn during the capture.
    pub fn unmute_debug_output(&self) {
        // SAFETY: a documented option and value.
        unsafe { (self.api.set_capture_option_u32)(OPTION_DEBUG_OUTPUT_MUTE, 0) };
    }

    pub fn debug_output_muted(&self) -> bool {
        // SAFETY: as above.
        unsafe { (self.api.get_capture_option_u32)(OPTION_DEBUG_OUTPUT_MUTE) != 0 }
    }

    /// Starts capturing every Vulkan call of this process until `end_frame`, and names the
    /// capture. Null device and window: the only device there is.
    pub fn start_frame(&self, title: &str) {
        // SAFETY: null pointers are RenderDoc's wildcards.
        unsafe { (self.api.start_frame_capture)(std::ptr::null_mut(), std::ptr::null_mut()) };
        if let Ok(title) = CString::new(title.replace('\0', " ")) {
            // SAFETY: a NUL-terminated string that outlives the call.
            unsafe { (self.api.set_capture_title)(title.as_ptr()) };
        }
    }

    pub fn is_capturing(&self) -> bool {
        // SAFETY: no arguments.
        unsafe { (self.api.is_frame_capturing)() != 0 }
    }

    /// Ends the capture; the path of the .rdc written, when RenderDoc wrote one.
    pub fn end_frame(&self) -> Option<String> {
        // SAFETY: as start_frame.
        let ok = unsafe { (self.api.end_frame_capture)(std::ptr::null_mut(), std::ptr::null_mut()) };
        if ok == 0 {
            return None;
        }
        // SAFETY: no arguments.
        let count = unsafe { (self.api.get_num_captures)() };
        let last = count.checked_sub(1)?;
        let mut length = 0u32;
        // SAFETY: a null buffer asks for the path's length (with its NUL).
        if unsafe { (self.api.get_capture)(last, std::ptr::null_mut(), &mut length, std::ptr::null_mut()) } == 0 {
            return None;
        }
        let mut path = vec![0 as c_char; length.max(1) as usize];
        // SAFETY: the buffer holds `length` characters.
        if unsafe { (self.api.get_capture)(last, path.as_mut_ptr(), &mut length, std::ptr::null_mut()) } == 0 {
            return None;
        }
        // SAFETY: RenderDoc wrote a NUL-terminated path into the buffer.
        Some(unsafe { CStr::from_ptr(path.as_ptr()) }.to_string_lossy().into_owned())
    }
}
