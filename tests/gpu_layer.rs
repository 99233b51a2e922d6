//! The GPU layer itself: the validation counter really counts, deferred destruction frees
//! what was dropped, allocations carry names, timestamps measure each planned pass, and a
//! device can be forced by name or index.

mod common;

use ash::vk;
use blinn::gpu::{Buffer, Context, ContextOptions};
use blinn::scene::builtin;
use blinn::settings::Settings;
use gpu_allocator::MemoryLocation;

#[test]
fn a_deliberate_api_misuse_is_counted_as_a_validation_error() {
    let ctx = common::validated_context();
    // A buffer with no usage flags breaks VUID-VkBufferCreateInfo-usage-requiredbitmask.
    let info = vk::BufferCreateInfo::default().size(16).usage(vk::BufferUsageFlags::empty());
    // SAFETY: the buffer is destroyed right away and never bound or used.
    unsafe {
        if let Ok(buffer) = ctx.device().create_buffer(&info, None) {
            ctx.device().destroy_buffer(buffer, None);
        }
    }
    let counts = ctx.validation_counts().unwrap();
    assert!(counts.errors >= 1, "the misuse went unnoticed: {counts:?}");
    assert!(counts.first_messages.iter().any(|m| m.contains("usage-requiredbitmask")), "{counts:?}");
}

#[test]
fn validation_messages_name_the_objects_involved() {
    let ctx = common::validated_context();
    let buffer =
        Buffer::new(&ctx, "named scratch", 64, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuOnly).unwrap();
    // Filling a buffer created without TRANSFER_DST breaks VUID-vkCmdFillBuffer-dstBuffer-00029;
    // the fill stays inside the buffer, so what the driver does with it is harmless.
    ctx.submit_and_wait("misaligned fill", |cmd| {
        // SAFETY: the buffer outlives the submission, which is waited on.
        unsafe { ctx.device().cmd_fill_buffer(cmd, buffer.raw(), 0, 4, 0) };
        Ok(())
    })
    .unwrap();
    let counts = ctx.validation_counts().unwrap();
    assert!(counts.errors >= 1, "the misuse went unnoticed: {counts:?}");
    assert!(counts.first_messages.iter().any(|m| m.contains("named scratch")), "{counts:?}");
}

#[test]
fn dropped_buffers_wait_in_the_deferred_queue_until_collected() {
    let ctx = common::validated_context();
    let buffer =
        Buffer::new(&ctx, "scratch", 4096, vk::BufferUsageFlags::STORAGE_BUFFER, MemoryLocation::GpuOnly).unwrap();
    let named = ctx.memory_report().allocations.iter().any(|a| a.name == "scratch");
    assert!(named, "the allocation should carry the buffer's name");
    ctx.submit_and_wait("empty", |_| Ok(())).unwrap();
    drop(buffer);
    assert_eq!(ctx.pending_destructions(), 1, "a dropped buffer is retired, not destroyed at once");
    ctx.collect_garbage();
    assert_eq!(ctx.pending_destructions(), 0);
    assert!(ctx.memory_report().allocations.iter().all(|a| a.name != "scratch"));
    common::assert_validation_clean(ctx);
}

#[test]
fn every_planned_pass_gets_a_gpu_time_and_runs_in_plan_order() {
    let scene = builtin::load("default").unwrap();
    let settings = Settings { width: 64, height: 48, ..Settings::default() };
    let frame = common::render(&scene, &settings);
    let plan = blinn::plan::FramePlan::build(&scene, &settings, &blinn::plan::DeviceLimits::UNLIMITED).unwrap();
    let planned: Vec<_> = plan.passes.iter().map(|p| p.kind).collect();
    assert_eq!(frame.recorded, planned);
    let timed: Vec<_> = frame.pass_gpu_ms.iter().map(|(name, _)| name.as_str()).collect();
    assert_eq!(timed, planned.iter().map(|k| k.label()).collect::<Vec<_>>());
    assert!(frame.pass_gpu_ms.iter().all(|(_, ms)| ms.is_finite() && *ms > 0.0), "{:?}", frame.pass_gpu_ms);
    assert!(frame.readback_gpu_ms.is_some_and(|ms| ms.is_finite() && ms >= 0.0), "the readback copy is timed too");
}

#[test]
fn a_device_can_be_forced_by_index_and_an_unknown_name_is_a_usage_error() {
    common::validated_context(); // fails with install help if there is no device at all
    let ctx =
        Context::new(&ContextOptions { validation: true, device: Some("0".into()), ..Default::default() }).unwrap();
    assert!(!ctx.info().name.is_empty());
    common::assert_validation_clean(ctx);
    let err = Context::new(&ContextOptions {
        validation: false,
        device: Some("no such device".into()),
        ..Default::default()
    })
    .err()
    .expect("an unknown device name must fail");
    assert_eq!(err.exit_code(), 2, "{err}");
}
