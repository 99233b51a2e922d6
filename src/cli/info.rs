//! `blinn info`: the Vulkan loader, the validation layer, the devices and the one chosen.

use super::args::DeviceArgs;
use super::validation_verdict;
use blinn::gpu::instance::Instance;
use blinn::gpu::Context;
use std::process::ExitCode;

pub fn run(args: DeviceArgs) -> anyhow::Result<ExitCode> {
    let options = args.context_options();
    let instance = Instance::new(false, &[])?;
    // SAFETY: plain queries on a loaded entry.
    let version = unsafe { instance.entry.try_enumerate_instance_version() }.ok().flatten().unwrap_or(0);
    let layers = unsafe { instance.entry.enumerate_instance_layer_properties() }.unwrap_or_default();
    let has_validation =
        layers.iter().any(|l| l.layer_name_as_c_str().is_ok_and(|n| n.to_bytes() == b"VK_LAYER_KHRONOS_validation"));
    say!(
        "Vulkan loader {}.{}.{}",
        ash::vk::api_version_major(version),
        ash::vk::api_version_minor(version),
        ash::vk::api_version_patch(version)
    );
    say!(
        "validation layer: {}",
        if has_validation {
            "VK_LAYER_KHRONOS_validation available"
        } else {
            "not installed (apt-get install vulkan-validationlayers)"
        }
    );
    let devices = blinn::gpu::context::list_devices(&instance)?;
    say!("devices:");
    for (i, d) in devices.iter().enumerate() {
        say!("  {i}: {}", d.describe());
    }
    drop(instance);
    let ctx = Context::new(&options)?;
    let info = ctx.info();
    say!("chosen: {} ({}; {} {})", info.name, info.kind.name(), info.driver_name, info.driver_info);
    say!("  timestamps: {} valid bits, {} ns per tick", info.timestamp_valid_bits, info.timestamp_period);
    Ok(validation_verdict(ctx, ()))
}
