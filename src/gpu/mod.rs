//! The Vulkan layer over ash. It knows no scene and no pass: devices, memory, resources,
//! commands, barriers, queries and debug names.

pub mod barriers;
pub mod blit;
pub mod buffer;
pub mod commands;
pub mod context;
pub mod deferred;
pub mod descriptors;
pub mod device_select;
pub mod image;
pub mod image_use;
pub mod instance;
pub mod labels;
pub mod pipeline;
pub mod pipeline_cache;
pub mod queries;
pub mod readback;
pub mod recording;
pub mod renderdoc;
pub mod sampler;
pub mod shader;
pub mod specialize;
pub mod spirv;
pub mod upload;
pub mod validation;

pub use barriers::BarrierBatch;
pub use buffer::Buffer;
pub use context::{Context, ContextOptions, DeviceInfo};
pub use image::{Image, ImageDesc, ImageShape};
pub use image_use::ImageUse;
pub use validation::ValidationCounts;
