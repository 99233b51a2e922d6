//! Which physical device to use: a real GPU when one is present, lavapipe otherwise, or the one
//! the user names with `--device` / `BLINN_DEVICE`. Pure logic, tested without a device.

use crate::error::{Error, Result};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviceKind {
    Discrete,
    Integrated,
    Virtual,
    Cpu,
    Other,
}

impl DeviceKind {
    /// Lower is preferred: a discrete GPU first, a software rasteriser last.
    fn preference(self) -> u8 {
        match self {
            DeviceKind::Discrete => 0,
            DeviceKind::Integrated => 1,
            DeviceKind::Virtual => 2,
            DeviceKind::Other => 3,
            DeviceKind::Cpu => 4,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            DeviceKind::Discrete => "discrete GPU",
            DeviceKind::Integrated => "integrated GPU",
            DeviceKind::Virtual => "virtual GPU",
            DeviceKind::Cpu => "CPU (software)",
            DeviceKind::Other => "other",
        }
    }
}

/// What we know about a device before choosing it.
#[derive(Clone, Debug)]
pub struct DeviceCandidate {
    pub name: String,
    pub kind: DeviceKind,
    /// Packed Vulkan API version the device supports.
    pub api_version: u32,
    pub has_graphics_queue: bool,
    /// A Vulkan 1.2 device with the extensions that became the 1.3 features blinn uses
    /// (PROMOTED_EXTENSIONS): RenderDoc advertises 1.2 on devices whose buffer device
    /// addresses it cannot capture, lavapipe among them.
    pub has_promoted_extensions: bool,
}

pub const REQUIRED_API: u32 = ash::vk::API_VERSION_1_3;

/// What a Vulkan 1.2 device needs to stand in for 1.3: dynamic rendering, synchronization2,
/// the cull-mode and front-face dynamic state, and vkCmdBlitImage2.
pub const PROMOTED_EXTENSIONS: [&std::ffi::CStr; 4] = [
    c"VK_KHR_dynamic_rendering",
    c"VK_KHR_synchronization2",
    c"VK_EXT_extended_dynamic_state",
    c"VK_KHR_copy_commands2",
];

/// Whether the physical device offers the extension.
pub fn has_extension(instance: &ash::Instance, pd: ash::vk::PhysicalDevice, name: &std::ffi::CStr) -> bool {
    // SAFETY: plain query on a valid physical device.
    let extensions = unsafe { instance.enumerate_device_extension_properties(pd) }.unwrap_or_default();
    extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(name))
}

impl DeviceCandidate {
    pub fn usable(&self) -> bool {
        self.has_graphics_queue
            && (self.api_version >= REQUIRED_API
                || (self.api_version >= ash::vk::API_VERSION_1_2 && self.has_promoted_extensions))
    }

    /// Whether blinn runs it through the core 1.3 commands (else their extensions).
    pub fn core_1_3(&self) -> bool {
        self.api_version >= REQUIRED_API
    }

    pub fn describe(&self) -> String {
        format!(
            "{} ({}, Vulkan {}.{}.{})",
            self.name,
            self.kind.name(),
            ash::vk::api_version_major(self.api_version),
            ash::vk::api_version_minor(self.api_version),
            ash::vk::api_version_patch(self.api_version)
        )
    }
}

/// Picks a device. `wanted` is a case-insensitive part of the device name, or its index.
pub fn choose(candidates: &[DeviceCandidate], wanted: Option<&str>) -> Result<usize> {
    if candidates.is_empty() {
        return Err(Error::NoDevice(NO_DEVICE_HELP.to_string()));
    }
    let list = || {
        candidates.iter().enumerate().map(|(i, c)| format!("  {i}: {}", c.describe())).collect::<Vec<_>>().join("\n")
    };
    if let Some(wanted) = wanted.map(str::trim).filter(|w| !w.is_empty()) {
        let by_index = wanted.parse::<usize>().ok().filter(|&i| i < candidates.len());
        let lower = wanted.to_lowercase();
        let found = by_index.or_else(|| candidates.iter().position(|c| c.name.to_lowercase().contains(&lower)));
        let Some(index) = found else {
            return Err(Error::Usage(format!("no Vulkan device matches '{wanted}'; devices:\n{}", list())));
        };
        if !candidates[index].usable() {
            return Err(Error::Unsupported(format!(
                "device {} cannot be used: blinn needs Vulkan 1.3 (or 1.2 with VK_KHR_dynamic_rendering, VK_KHR_synchronization2, VK_EXT_extended_dynamic_state and VK_KHR_copy_commands2) and a graphics queue",
                candidates[index].describe()
            )));
        }
        return Ok(index);
    }
    candidates
        .iter()
        .enumerate()
        .filter(|(_, c)| c.usable())
        .min_by_key(|(i, c)| (c.kind.preference(), *i))
        .map(|(i, _)| i)
        .ok_or_else(|| Error::NoDevice(format!("no device supports Vulkan 1.3 with a graphics queue:\n{}", list())))
}

pub const NO_DEVICE_HELP: &str = "no Vulkan device found. On Debian/Ubuntu install the software driver \
(lavapipe) and the loader with `scripts/install-deps` (or `apt-get install mesa-vulkan-drivers \
libvulkan1`), then check with `vulkaninfo --summary`";

#[cfg(test)]
mod tests {
    use super::*;

    fn dev(name: &str, kind: DeviceKind) -> DeviceCandidate {
        DeviceCandidate {
            name: name.into(),
            kind,
            api_version: REQUIRED_API,
            has_graphics_queue: true,
            has_promoted_extensions: false,
        }
    }

    #[test]
    fn prefers_a_real_gpu_over_lavapipe() {
        let devices = [dev("llvmpipe (LLVM 15)", DeviceKind::Cpu), dev("NVIDIA H100", DeviceKind::Discrete)];
        assert_eq!(choose(&devices, None).unwrap(), 1);
    }

    #[test]
    fn falls_back_to_lavapipe() {
        let devices = [dev("llvmpipe (LLVM 15)", DeviceKind::Cpu)];
        assert_eq!(choose(&devices, None).unwrap(), 0);
    }

    #[test]
    fn forced_by_name_or_index() {
        let devices = [dev("NVIDIA H100", DeviceKind::Discrete), dev("llvmpipe (LLVM 15)", DeviceKind::Cpu)];
        assert_eq!(choose(&devices, Some("LLVMPIPE")).unwrap(), 1);
        assert_eq!(choose(&devices, Some("1")).unwrap(), 1);
        let err = choose(&devices, Some("radeon")).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("llvmpipe"), "{err}");
    }

    #[test]
    fn skips_devices_without_vulkan_1_3() {
        let mut old = dev("Old GPU", DeviceKind::Discrete);
        old.api_version = ash::vk::API_VERSION_1_2;
        let devices = [old, dev("llvmpipe", DeviceKind::Cpu)];
        assert_eq!(choose(&devices, None).unwrap(), 1);
        assert!(matches!(choose(&devices, Some("old")), Err(Error::Unsupported(_))));
        // The same 1.2 device with the extensions 1.3 promoted (RenderDoc on lavapipe) is fine.
        let mut with_extensions = dev("Old GPU", DeviceKind::Discrete);
        with_extensions.api_version = ash::vk::API_VERSION_1_2;
        with_extensions.has_promoted_extensions = true;
        assert!(with_extensions.usable() && !with_extensions.core_1_3());
    }

    #[test]
    fn no_device_says_what_to_install() {
        let err = choose(&[], None).unwrap_err();
        assert!(err.to_string().contains("mesa-vulkan-drivers"));
    }
}
