//! The device context: instance, chosen physical device, one graphics queue, the allocator,
//! the submission timeline and the deferred-destruction queue. Resources keep an
//! `Arc<Shared>` so that the device outlives every object made from it.

use super::commands::Commands;
use super::deferred::{DeferredQueue, Retired};
use super::device_select::{self, DeviceCandidate, DeviceKind};
use super::instance::Instance;
use super::pipeline_cache;
use super::validation::ValidationCounts;
use crate::error::{Error, Result, VkContext};
use ash::{ext, vk};
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme, Allocator, AllocatorCreateDesc};
use gpu_allocator::MemoryLocation;
use std::mem::ManuallyDrop;
use std::sync::{Arc, Mutex, MutexGuard};

/// How to set up the device.
#[derive(Clone, Debug, Default)]
pub struct ContextOptions {
    /// Khronos validation with synchronization validation, and a message counter.
    pub validation: bool,
    /// Part of a device name, or an index (`--device`, `BLINN_DEVICE`).
    pub device: Option<String>,
    /// Instance extensions a window's surface needs (ash_window); with any, the device
    /// also gets VK_KHR_swapchain.
    pub surface_extensions: Vec<*const std::ffi::c_char>,
}

impl ContextOptions {
    /// `BLINN_VALIDATION=1` and `BLINN_DEVICE=NAME` from the environment.
    pub fn from_env() -> Self {
        let validation = std::env::var("BLINN_VALIDATION").is_ok_and(|v| v != "0" && !v.is_empty());
        let device = std::env::var("BLINN_DEVICE").ok().filter(|d| !d.is_empty());
        ContextOptions { validation, device, surface_extensions: Vec::new() }
    }
}

/// What the chosen device is, for `blinn info`, timings and capture manifests.
#[derive(Clone, Debug)]
pub struct DeviceInfo {
    pub name: String,
    pub kind: DeviceKind,
    pub api_version: u32,
    pub driver_name: String,
    pub driver_info: String,
    /// Nanoseconds per timestamp tick.
    pub timestamp_period: f32,
    pub timestamp_valid_bits: u32,
    pub max_anisotropy: f32,
    pub max_image_dimension_2d: u32,
    pub min_uniform_buffer_offset_alignment: u64,
    /// The most bytes one uniform-buffer descriptor may see (the scene's lights are one).
    pub max_uniform_buffer_range: u32,
    /// How many sampled images one shader stage may see (the smaller of the per-stage
    /// sampler and sampled-image limits): textures, the shadow atlas and the environment share it.
    pub max_per_stage_samplers: u32,
    /// The samplerAnisotropy feature (enabled when present).
    pub sampler_anisotropy: bool,
    /// The pipelineStatisticsQuery feature (enabled when present).
    pub pipeline_statistics: bool,
    /// The tessellationShader feature (enabled when present): displacement mapping.
    pub tessellation: bool,
    /// maxTessellationGenerationLevel: the largest tessellation level.
    pub max_tessellation_level: u32,
}

pub struct Shared {
    pub instance: Instance,
    pub physical: vk::PhysicalDevice,
    pub device: ash::Device,
    /// The 1.3 commands, core or through their extensions.
    pub commands: Commands,
    /// Every pipeline is made through it; written back to `cache_path` on drop.
    pipeline_cache: vk::PipelineCache,
    cache_path: Option<std::path::PathBuf>,
    cache_status: pipeline_cache::CacheStatus,
    pub debug_utils: Option<ext::debug_utils::Device>,
    pub queue: vk::Queue,
    pub queue_family: u32,
    pub info: DeviceInfo,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    deferred: Mutex<DeferredQueue>,
    /// Signalled with value N when submission N completes.
    timeline: vk::Semaphore,
    last_submitted: Mutex<u64>,
    command_pool: Mutex<vk::CommandPool>,
}

/// The entry point of the GPU layer; cheap to clone.
#[derive(Clone)]
pub struct Context {
    pub(crate) shared: Arc<Shared>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    // A panic while holding one of these locks leaves plain data behind; keep going.
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl Context {
    pub fn new(options: &ContextOptions) -> Result<Context> {
        let instance = Instance::new(options.validation, &options.surface_extensions)?;
        let (physical, candidate, queue_family) = pick_physical_device(&instance, options.device.as_deref())?;
        let mut info = read_device_info(&instance.raw, physical, &candidate);
        let features = optional_features(&instance.raw, physical);
        info.sampler_anisotropy = features.sampler_anisotropy == vk::TRUE;
        info.pipeline_statistics = features.pipeline_statistics_query == vk::TRUE;
        info.tessellation = features.tessellation_shader == vk::TRUE;
        let core = candidate.core_1_3();
        let swapchain = !options.surface_extensions.is_empty();
        let device = create_device(&instance.raw, physical, queue_family, &features, core, swapchain)?;
        let commands = Commands::new(&instance.raw, &device, core);
        // SAFETY: plain query on the chosen physical device.
        let props = unsafe { instance.raw.get_physical_device_properties(physical) };
        let cache_path = pipeline_cache::path_for(&props);
        let (seed, cache_status) = pipeline_cache::load(cache_path.as_deref(), &props);
        let cache_info = vk::PipelineCacheCreateInfo::default().initial_data(&seed);
        // SAFETY: the seed passed blinn's and the driver header's checks (pipeline_cache.rs).
        let pipeline_cache = unsafe { device.create_pipeline_cache(&cache_info, None) }.vk("vkCreatePipelineCache")?;
        // SAFETY: family and index were requested above.
        let queue = unsafe { device.get_device_queue(queue_family, 0) };
        let debug_utils = instance.debug_utils.as_ref().map(|_| ext::debug_utils::Device::new(&instance.raw, &device));
        let allocator = create_allocator(&instance.raw, &device, physical)?;
        let timeline = create_timeline(&device)?;
        let command_pool = create_command_pool(&device, queue_family)?;

        let ctx = Context {
            shared: Arc::new(Shared {
                instance,
                physical,
                device,
                commands,
                pipeline_cache,
                cache_path,
                cache_status,
                debug_utils,
                queue,
                queue_family,
                info,
                allocator: ManuallyDrop::new(Mutex::new(allocator)),
                deferred: Mutex::new(DeferredQueue::default()),
                timeline,
                last_submitted: Mutex::new(0),
                command_pool: Mutex::new(command_pool),
            }),
        };
        ctx.set_name(ctx.shared.timeline, "submission timeline");
        ctx.set_name(command_pool, "command pool");
        Ok(ctx)
    }

    /// The Vulkan 1.3 commands blinn records (see commands.rs): call these, not the
    /// ash::Device methods of the same names, which a 1.2 device does not have.
    pub fn cmds(&self) -> &Commands {
        &self.shared.commands
    }

    pub fn entry(&self) -> &ash::Entry {
        &self.shared.instance.entry
    }

    /// The one queue (graphics, compute, and present for the viewer), and its family.
    pub fn queue(&self) -> (vk::Queue, u32) {
        (self.shared.queue, self.shared.queue_family)
    }

    /// Waits until the device has finished everything, then frees what was retired.
    pub fn wait_idle(&self) -> Result<()> {
        // SAFETY: the device is valid; the queue is only used from this thread.
        unsafe { self.shared.device.device_wait_idle() }.vk("vkDeviceWaitIdle")?;
        // Everything submitted so far is done: let the deferred queue see it.
        self.shared.collect_garbage();
        Ok(())
    }

    /// The pipeline cache every pipeline is created with.
    pub fn pipeline_cache(&self) -> vk::PipelineCache {
        self.shared.pipeline_cache
    }

    /// Whether the pipeline cache file was found and used (`--timings`).
    pub fn pipeline_cache_status(&self) -> &pipeline_cache::CacheStatus {
        &self.shared.cache_status
    }

    pub fn device(&self) -> &ash::Device {
        &self.shared.device
    }

    pub fn info(&self) -> &DeviceInfo {
        &self.shared.info
    }

    pub fn instance(&self) -> &ash::Instance {
        &self.shared.instance.raw
    }

    pub fn physical_device(&self) -> vk::PhysicalDevice {
        self.shared.physical
    }

    /// Validation messages so far; `None` when validation is off.
    pub fn validation_counts(&self) -> Option<ValidationCounts> {
        self.shared.instance.validation.as_ref().map(|log| log.counts())
    }

    /// The validation log itself, which outlives the context: messages reported while the
    /// device and instance are destroyed (leaked objects, for one) are counted there too.
    pub fn validation_log(&self) -> Option<std::sync::Arc<super::validation::ValidationLog>> {
        self.shared.instance.validation.clone()
    }

    /// Names an object for validation messages, RenderDoc and leak reports.
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(du) = &self.shared.debug_utils else {
            return;
        };
        let Ok(name) = std::ffi::CString::new(name.replace('\0', " ")) else {
            return;
        };
        let info = vk::DebugUtilsObjectNameInfoEXT::default().object_handle(handle).object_name(&name);
        // SAFETY: the handle belongs to this device; naming is best effort.
        let _ = unsafe { du.set_debug_utils_object_name(&info) };
    }

    pub fn allocate(
        &self,
        name: &str,
        requirements: vk::MemoryRequirements,
        location: MemoryLocation,
        linear: bool,
    ) -> Result<Allocation> {
        let desc = AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        };
        lock(&self.shared.allocator).allocate(&desc).map_err(|e| match e {
            gpu_allocator::AllocationError::OutOfMemory => {
                Error::OutOfMemory { what: name.to_string(), detail: format!("{} bytes", requirements.size) }
            }
            other => Error::Unsupported(format!("allocating {name}: {other}")),
        })
    }

    /// Total bytes in live allocations, and the allocator's report for listings.
    pub fn memory_report(&self) -> gpu_allocator::AllocatorReport {
        lock(&self.shared.allocator).generate_report()
    }

    /// Queues an object for destruction once the GPU is done with everything submitted so far.
    pub fn retire(&self, object: Retired) {
        self.shared.retire(object);
    }

    /// Records commands with `record`, submits them, waits for completion, and frees what
    /// became unused. Offscreen rendering is one submission at a time, so waiting here is the
    /// simple and correct choice.
    pub fn submit_and_wait(&self, name: &str, record: impl FnOnce(vk::CommandBuffer) -> Result<()>) -> Result<()> {
        let device = &self.shared.device;
        let pool = lock(&self.shared.command_pool);
        let alloc_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(*pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: the pool is externally synchronised by the mutex held for this whole call.
        let cmd = unsafe { device.allocate_command_buffers(&alloc_info) }.vk("vkAllocateCommandBuffers")?[0];
        self.set_name(cmd, name);
        let result = (|| {
            let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            // SAFETY: fresh command buffer from our pool.
            unsafe { device.begin_command_buffer(cmd, &begin) }.vk("vkBeginCommandBuffer")?;
            record(cmd)?;
            // SAFETY: recording was begun above.
            unsafe { device.end_command_buffer(cmd) }.vk("vkEndCommandBuffer")?;
            let value = {
                let mut last = lock(&self.shared.last_submitted);
                *last += 1;
                *last
            };
            let cmd_info = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
            let signal = [vk::SemaphoreSubmitInfo::default()
                .semaphore(self.shared.timeline)
                .value(value)
                .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
            let submit = [vk::SubmitInfo2::default().command_buffer_infos(&cmd_info).signal_semaphore_infos(&signal)];
            // SAFETY: single queue, used only under the command-pool lock held here.
            unsafe { self.shared.commands.queue_submit2(self.shared.queue, &submit, vk::Fence::null()) }
                .vk("vkQueueSubmit2")?;
            self.wait_for(value)
        })();
        // SAFETY: either the submission finished (waited above) or it never reached the queue.
        unsafe { device.free_command_buffers(*pool, &[cmd]) };
        drop(pool);
        self.collect_garbage();
        result
    }

    fn wait_for(&self, value: u64) -> Result<()> {
        let semaphores = [self.shared.timeline];
        let values = [value];
        let wait = vk::SemaphoreWaitInfo::default().semaphores(&semaphores).values(&values);
        // SAFETY: the timeline belongs to this device.
        unsafe { self.shared.device.wait_semaphores(&wait, u64::MAX) }.vk("vkWaitSemaphores")
    }

    /// Destroys retired objects whose submissions have completed.
    pub fn collect_garbage(&self) {
        self.shared.collect_garbage();
    }

    /// Objects still waiting in the deferred-destruction queue.
    pub fn pending_destructions(&self) -> usize {
        lock(&self.shared.deferred).len()
    }
}

impl Shared {
    pub fn retire(&self, object: Retired) {
        let after = *lock(&self.last_submitted);
        lock(&self.deferred).push(after, object);
    }

    fn collect_garbage(&self) {
        // SAFETY: the timeline belongs to this device.
        let completed = unsafe { self.device.get_semaphore_counter_value(self.timeline) }.unwrap_or(0);
        let mut allocator = lock(&self.allocator);
        lock(&self.deferred).collect(completed, &self.device, &mut allocator);
    }
}

impl Drop for Shared {
    fn drop(&mut self) {
        // SAFETY: last owner: wait for the GPU, destroy every child, then the allocator, then
        // the device; the instance field drops after this body.
        unsafe {
            let _ = self.device.device_wait_idle();
            {
                let mut allocator = lock(&self.allocator);
                lock(&self.deferred).collect(u64::MAX, &self.device, &mut allocator);
            }
            if let Some(path) = &self.cache_path {
                if let Ok(data) = self.device.get_pipeline_cache_data(self.pipeline_cache) {
                    pipeline_cache::save(path, &data);
                }
            }
            self.device.destroy_pipeline_cache(self.pipeline_cache, None);
            self.device.destroy_command_pool(*lock(&self.command_pool), None);
            self.device.destroy_semaphore(self.timeline, None);
            ManuallyDrop::drop(&mut self.allocator);
            self.device.destroy_device(None);
        }
    }
}

/// The optional features blinn enables where the device has them: anisotropic filtering,
/// pipeline statistics queries and tessellation shaders.
fn optional_features(instance: &ash::Instance, physical: vk::PhysicalDevice) -> vk::PhysicalDeviceFeatures {
    // SAFETY: plain feature query on a valid physical device.
    let supported = unsafe { instance.get_physical_device_features(physical) };
    vk::PhysicalDeviceFeatures::default()
        .sampler_anisotropy(supported.sampler_anisotropy == vk::TRUE)
        .pipeline_statistics_query(supported.pipeline_statistics_query == vk::TRUE)
        .tessellation_shader(supported.tessellation_shader == vk::TRUE)
}

/// The logical device with one queue of `queue_family`, the 1.3 features blinn records with
/// (core on a 1.3 device, else through their extensions), and with `swapchain`, VK_KHR_swapchain.
fn create_device(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    queue_family: u32,
    features: &vk::PhysicalDeviceFeatures,
    core: bool,
    swapchain: bool,
) -> Result<ash::Device> {
    let priorities = [1.0f32];
    let queue_info =
        [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
    let mut features12 = vk::PhysicalDeviceVulkan12Features::default().timeline_semaphore(true);
    // maintenance4 (required of every 1.3 device) lets a vertex shader write outputs that a
    // fragment shader variant does not read, without a performance warning.
    let mut features13 =
        vk::PhysicalDeviceVulkan13Features::default().dynamic_rendering(true).synchronization2(true).maintenance4(true);
    // A 1.2 device (RenderDoc on lavapipe) gets the same features from their extensions.
    let mut dynamic_rendering = vk::PhysicalDeviceDynamicRenderingFeatures::default().dynamic_rendering(true);
    let mut synchronization2 = vk::PhysicalDeviceSynchronization2Features::default().synchronization2(true);
    let mut dynamic_state = vk::PhysicalDeviceExtendedDynamicStateFeaturesEXT::default().extended_dynamic_state(true);
    let mut maintenance4 = vk::PhysicalDeviceMaintenance4Features::default().maintenance4(true);
    let (extension_names, promoted_maintenance4) = device_extensions(instance, physical, core, swapchain);
    let mut device_info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queue_info)
        .enabled_features(features)
        .enabled_extension_names(&extension_names)
        .push_next(&mut features12);
    device_info = if core {
        device_info.push_next(&mut features13)
    } else {
        device_info.push_next(&mut dynamic_rendering).push_next(&mut synchronization2).push_next(&mut dynamic_state)
    };
    if promoted_maintenance4 {
        device_info = device_info.push_next(&mut maintenance4);
    }
    // SAFETY: the create info only points at locals; the physical device is valid.
    unsafe { instance.create_device(physical, &device_info, None) }.vk("vkCreateDevice")
}

/// The device extensions to enable, and whether VK_KHR_maintenance4 is among them (a 1.2
/// device that has it, which then also needs its feature struct).
fn device_extensions(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    core: bool,
    swapchain: bool,
) -> (Vec<*const std::ffi::c_char>, bool) {
    let mut extension_names: Vec<*const std::ffi::c_char> =
        if core { Vec::new() } else { device_select::PROMOTED_EXTENSIONS.iter().map(|e| e.as_ptr()).collect() };
    let promoted_maintenance4 = !core && device_select::has_extension(instance, physical, c"VK_KHR_maintenance4");
    if promoted_maintenance4 {
        extension_names.push(c"VK_KHR_maintenance4".as_ptr());
    }
    if swapchain {
        extension_names.push(ash::khr::swapchain::NAME.as_ptr());
    }
    (extension_names, promoted_maintenance4)
}

fn create_allocator(instance: &ash::Instance, device: &ash::Device, physical: vk::PhysicalDevice) -> Result<Allocator> {
    Allocator::new(&AllocatorCreateDesc {
        instance: instance.clone(),
        device: device.clone(),
        physical_device: physical,
        debug_settings: Default::default(),
        buffer_device_address: false,
        allocation_sizes: Default::default(),
    })
    .map_err(|e| Error::Unsupported(format!("gpu-allocator: {e}")))
}

/// The submission timeline, at 0: nothing submitted yet.
fn create_timeline(device: &ash::Device) -> Result<vk::Semaphore> {
    let mut timeline_type =
        vk::SemaphoreTypeCreateInfo::default().semaphore_type(vk::SemaphoreType::TIMELINE).initial_value(0);
    // SAFETY: valid device, local create infos.
    unsafe { device.create_semaphore(&vk::SemaphoreCreateInfo::default().push_next(&mut timeline_type), None) }
        .vk("vkCreateSemaphore")
}

/// The pool `submit_and_wait` takes its short-lived command buffers from.
fn create_command_pool(device: &ash::Device, queue_family: u32) -> Result<vk::CommandPool> {
    let pool_info = vk::CommandPoolCreateInfo::default()
        .queue_family_index(queue_family)
        .flags(vk::CommandPoolCreateFlags::TRANSIENT | vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
    // SAFETY: valid device, local create info.
    unsafe { device.create_command_pool(&pool_info, None) }.vk("vkCreateCommandPool")
}

fn pick_physical_device(
    instance: &Instance,
    wanted: Option<&str>,
) -> Result<(vk::PhysicalDevice, DeviceCandidate, u32)> {
    // SAFETY: plain enumeration on a valid instance.
    let physicals = unsafe { instance.raw.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
    let described: Vec<_> = physicals.iter().map(|&pd| describe(&instance.raw, pd)).collect();
    let candidates: Vec<_> = described.iter().map(|(c, _)| c.clone()).collect();
    let index = device_select::choose(&candidates, wanted)?;
    Ok((physicals[index], candidates[index].clone(), described[index].1.unwrap_or(0)))
}

/// All physical devices, for `blinn info`.
pub fn list_devices(instance: &Instance) -> Result<Vec<DeviceCandidate>> {
    // SAFETY: plain enumeration on a valid instance.
    let physicals = unsafe { instance.raw.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
    Ok(physicals.iter().map(|&pd| describe(&instance.raw, pd).0).collect())
}

/// The device as a selection candidate, and its first graphics+compute queue family.
fn describe(instance: &ash::Instance, pd: vk::PhysicalDevice) -> (DeviceCandidate, Option<u32>) {
    // SAFETY: valid physical device from the enumeration.
    let props = unsafe { instance.get_physical_device_properties(pd) };
    let queues = unsafe { instance.get_physical_device_queue_family_properties(pd) };
    let family = queues
        .iter()
        .position(|q| q.queue_flags.contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE))
        .map(|f| f as u32);
    let kind = match props.device_type {
        vk::PhysicalDeviceType::DISCRETE_GPU => DeviceKind::Discrete,
        vk::PhysicalDeviceType::INTEGRATED_GPU => DeviceKind::Integrated,
        vk::PhysicalDeviceType::VIRTUAL_GPU => DeviceKind::Virtual,
        vk::PhysicalDeviceType::CPU => DeviceKind::Cpu,
        _ => DeviceKind::Other,
    };
    let name = props.device_name_as_c_str().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let candidate = DeviceCandidate {
        name,
        kind,
        api_version: props.api_version,
        has_graphics_queue: family.is_some(),
        has_promoted_extensions: device_select::PROMOTED_EXTENSIONS
            .iter()
            .all(|e| device_select::has_extension(instance, pd, e)),
    };
    (candidate, family)
}

fn read_device_info(instance: &ash::Instance, pd: vk::PhysicalDevice, candidate: &DeviceCandidate) -> DeviceInfo {
    let mut driver = vk::PhysicalDeviceDriverProperties::default();
    let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut driver);
    // SAFETY: valid physical device; Vulkan 1.1+ query.
    unsafe { instance.get_physical_device_properties2(pd, &mut props2) };
    let limits = props2.properties.limits;
    let queues = unsafe { instance.get_physical_device_queue_family_properties(pd) };
    let valid_bits = queues
        .iter()
        .find(|q| q.queue_flags.contains(vk::QueueFlags::GRAPHICS))
        .map(|q| q.timestamp_valid_bits)
        .unwrap_or(0);
    DeviceInfo {
        name: candidate.name.clone(),
        kind: candidate.kind,
        api_version: candidate.api_version,
        driver_name: driver.driver_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        driver_info: driver.driver_info_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        timestamp_period: limits.timestamp_period,
        timestamp_valid_bits: valid_bits,
        max_anisotropy: limits.max_sampler_anisotropy,
        max_image_dimension_2d: limits.max_image_dimension2_d,
        min_uniform_buffer_offset_alignment: limits.min_uniform_buffer_offset_alignment,
        max_uniform_buffer_range: limits.max_uniform_buffer_range,
        max_per_stage_samplers: limits
            .max_per_stage_descriptor_samplers
            .min(limits.max_per_stage_descriptor_sampled_images),
        sampler_anisotropy: false,
        pipeline_statistics: false,
        tessellation: false,
        // llvmpipe (Mesa 22.3.6) reports 64 but drops patches from level 16 up: a sphere
        // tessellated at 16 loses a band of itself (tests/displacement.rs measured 740 pixels
        // wrong at 16 against 86 at 15). A CPU device tessellates up to 15.
        max_tessellation_level: if candidate.kind == DeviceKind::Cpu {
            limits.max_tessellation_generation_level.min(15)
        } else {
            limits.max_tessellation_generation_level
        },
    }
}
