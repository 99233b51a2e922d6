//! The Vulkan instance: loader, optional Khronos validation with synchronization validation,
//! and the debug-utils messenger that feeds the validation log.

use super::validation::{messenger_info, ValidationLog};
use crate::error::{Error, Result, VkContext};
use ash::{ext, vk};
use std::ffi::CStr;
use std::sync::Arc;

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

pub struct Instance {
    pub entry: ash::Entry,
    pub raw: ash::Instance,
    /// Present when VK_EXT_debug_utils is available: object names, labels, messenger.
    pub debug_utils: Option<ext::debug_utils::Instance>,
    messenger: vk::DebugUtilsMessengerEXT,
    /// Boxed so that its address, handed to the messenger, never moves.
    pub validation: Option<Arc<ValidationLog>>,
}

impl Instance {
    /// `surface_extensions`: what a window's surface needs (empty offscreen).
    pub fn new(validation: bool, surface_extensions: &[*const std::ffi::c_char]) -> Result<Self> {
        // SAFETY: loading the system Vulkan loader; failure is reported, not assumed.
        let entry = unsafe { ash::Entry::load() }.map_err(|e| {
            Error::NoDevice(format!(
                "cannot load the Vulkan loader (libvulkan.so.1): {e}. {}",
                super::device_select::NO_DEVICE_HELP
            ))
        })?;
        // SAFETY: plain queries on a loaded entry.
        let extensions = unsafe { entry.enumerate_instance_extension_properties(None) }
            .vk("vkEnumerateInstanceExtensionProperties")?;
        let has_debug_utils =
            extensions.iter().any(|e| e.extension_name_as_c_str().is_ok_and(|n| n == ext::debug_utils::NAME));
        if validation {
            // SAFETY: plain query.
            let layers =
                unsafe { entry.enumerate_instance_layer_properties() }.vk("vkEnumerateInstanceLayerProperties")?;
            if !layers.iter().any(|l| l.layer_name_as_c_str().is_ok_and(|n| n == VALIDATION_LAYER)) {
                return Err(Error::NoDevice(
                    "validation was requested (BLINN_VALIDATION=1 or a test) but VK_LAYER_KHRONOS_validation \
                     is not installed: run scripts/install-deps or `apt-get install vulkan-validationlayers`"
                        .into(),
                ));
            }
            if !has_debug_utils {
                return Err(Error::Unsupported("validation needs VK_EXT_debug_utils, which the loader lacks".into()));
            }
        }

        let app = vk::ApplicationInfo::default()
            .application_name(c"blinn")
            .engine_name(c"blinn")
            .api_version(vk::API_VERSION_1_3);
        let mut ext_names = Vec::new();
        if has_debug_utils {
            ext_names.push(ext::debug_utils::NAME.as_ptr());
        }
        ext_names.extend_from_slice(surface_extensions);
        let layer_names = if validation { vec![VALIDATION_LAYER.as_ptr()] } else { Vec::new() };
        let log = validation.then(|| Arc::new(ValidationLog::default()));
        let enabled_features = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enabled_features);
        let mut instance_messenger = log.as_deref().map(messenger_info);
        let mut info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_extension_names(&ext_names)
            .enabled_layer_names(&layer_names);
        if let Some(messenger) = instance_messenger.as_mut() {
            // Chained here as well, so that messages during instance creation are counted.
            info = info.push_next(&mut features).push_next(messenger);
        }
        // SAFETY: every pointer in `info` refers to locals that outlive the call.
        let raw = unsafe { entry.create_instance(&info, None) }.map_err(|e| match e {
            vk::Result::ERROR_INCOMPATIBLE_DRIVER => Error::NoDevice(super::device_select::NO_DEVICE_HELP.into()),
            other => Error::Vulkan { call: "vkCreateInstance", result: other },
        })?;
        let debug_utils = has_debug_utils.then(|| ext::debug_utils::Instance::new(&entry, &raw));
        let messenger = match (&debug_utils, log.as_deref()) {
            (Some(du), Some(log)) => {
                // SAFETY: the log outlives the messenger (see Drop).
                unsafe { du.create_debug_utils_messenger(&messenger_info(log), None) }
                    .vk("vkCreateDebugUtilsMessengerEXT")?
            }
            _ => vk::DebugUtilsMessengerEXT::null(),
        };
        Ok(Instance { entry, raw, debug_utils, messenger, validation: log })
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the device and every child object are destroyed before the instance (the
        // context drops its device first); the messenger goes before the log it points to.
        unsafe {
            if let Some(du) = &self.debug_utils {
                if self.messenger != vk::DebugUtilsMessengerEXT::null() {
                    du.destroy_debug_utils_messenger(self.messenger, None);
                }
            }
            self.raw.destroy_instance(None);
        }
    }
}
