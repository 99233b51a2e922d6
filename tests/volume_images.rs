//! 3D images in the GPU layer, read back through shaders/volume_cases.comp under validation:
//! every volume format uploads texel for texel, a run of slices replaces only those slices,
//! the third address mode (repeat, clamp to edge, clamp to border) and trilinear filtering
//! sample as Vulkan says, the blitted mip chain equals the CPU box filter, and a 1x1x1
//! volume works.

mod common;
mod kernels;

use ash::vk;
use blinn::gpu::sampler::{Sampler, SamplerInfo};
use blinn::gpu::upload::{upload_slices, TexelBlocks};
use blinn::gpu::{Context, ImageUse};
use blinn::gpu_scene::volumes::{upload_volume, vk_format, VolumeMips};
use blinn::scene::volume::{VolumeData, VolumeFormat};
use glam::{Vec3, Vec4};
use half::f16;
use kernels::volume_cases::{read, VolumeRead};

fn sampler(ctx: &Context, filter: vk::Filter, address_w: vk::SamplerAddressMode) -> Sampler {
    let info = SamplerInfo {
        mag: filter,
        min: filter,
        mipmap: Some(vk::SamplerMipmapMode::NEAREST),
        address_u: vk::SamplerAddressMode::CLAMP_TO_EDGE,
        address_v: vk::SamplerAddressMode::CLAMP_TO_EDGE,
        address_w,
        border: vk::BorderColor::FLOAT_OPAQUE_WHITE,
        max_anisotropy: 1,
    };
    Sampler::new(ctx, "volume test sampler", &info).unwrap()
}

/// A value in 0..1 that differs between neighbours along every axis.
fn value(x: u32, y: u32, z: u32, channel: u32) -> f32 {
    ((x + 2 * y + 3 * z + 5 * channel) % 7) as f32 / 6.0
}

fn volume(name: &str, size: (u32, u32, u32), format: VolumeFormat) -> VolumeData {
    VolumeData::from_fn(name, size, format, |x, y, z| std::array::from_fn(|c| value(x, y, z, c as u32)))
}

/// Every texel of level `level` (of size `size`), read with texelFetch.
fn fetch_all(ctx: &Context, image: &blinn::gpu::Image, level: u32) -> Vec<Vec4> {
    let (w, h, d) = image.level_extent(level);
    let reads: Vec<VolumeRead> = (0..d)
        .flat_map(|z| (0..h).flat_map(move |y| (0..w).map(move |x| VolumeRead::Fetch { texel: [x, y, z], level })))
        .collect();
    read(ctx, image, &sampler(ctx, vk::Filter::NEAREST, vk::SamplerAddressMode::REPEAT), &reads).unwrap()
}

/// What the format stores for value v.
fn stored(format: VolumeFormat, v: f32) -> f32 {
    match format {
        VolumeFormat::R8 | VolumeFormat::Rgba8 => (v * 255.0).round() / 255.0,
        VolumeFormat::R16F => f16::from_f32(v).to_f32(),
        VolumeFormat::R32F => v,
    }
}

#[test]
fn every_volume_format_uploads_texel_for_texel() {
    let ctx = common::validated_context();
    for format in [VolumeFormat::R8, VolumeFormat::R16F, VolumeFormat::R32F, VolumeFormat::Rgba8] {
        let data = volume(&format!("{} volume", format.name()), (5, 4, 3), format);
        let up = upload_volume(&ctx, &data, VolumeMips::None, ImageUse::SampledByCompute).unwrap();
        assert!(up.image.is_volume() && up.image.depth() == 3 && up.image.mip_levels() == 1);
        let texels = fetch_all(&ctx, &up.image, 0);
        for (i, t) in texels.iter().enumerate() {
            let (x, y, z) = ((i % 5) as u32, ((i / 5) % 4) as u32, (i / 20) as u32);
            // Vulkan's unorm-to-float conversion need not round correctly: llvmpipe's is off
            // by one ulp on some codes (213 / 255 reads 0.8352942).
            for c in 0..format.channels() {
                let want = stored(format, value(x, y, z, c as u32));
                assert!(
                    (t[c] - want).abs() <= 1e-7,
                    "{} texel ({x}, {y}, {z}): {} against {want}",
                    format.name(),
                    t[c]
                );
            }
        }
    }
    common::assert_validation_clean(ctx);
}

#[test]
fn uploading_slices_replaces_only_those_slices() {
    let ctx = common::validated_context();
    let whole = volume("sliced volume", (4, 3, 5), VolumeFormat::R32F);
    let up = upload_volume(&ctx, &whole, VolumeMips::None, ImageUse::SampledByCompute).unwrap();
    let other = VolumeData::from_fn("other", (4, 3, 5), VolumeFormat::R32F, |x, y, z| [(x + y + z) as f32 + 10.0; 4]);
    let format = vk_format(VolumeFormat::R32F);
    upload_slices(&ctx, &up.image, 1, 2, &other.slice_bytes(1, 2), TexelBlocks::of(format)).unwrap();
    // A run past the end, or of the wrong size, is refused before anything is copied.
    assert!(upload_slices(&ctx, &up.image, 4, 2, &other.slice_bytes(3, 2), TexelBlocks::of(format)).is_err());
    assert!(upload_slices(&ctx, &up.image, 0, 1, &[0; 3], TexelBlocks::of(format)).is_err());
    make_sampled(&ctx, &up.image);
    let texels = fetch_all(&ctx, &up.image, 0);
    for (i, t) in texels.iter().enumerate() {
        let (x, y, z) = ((i % 4) as u32, ((i / 4) % 3) as u32, (i / 12) as u32);
        let want = if (1..3).contains(&z) { (x + y + z) as f32 + 10.0 } else { value(x, y, z, 0) };
        assert_eq!(t.x, want, "texel ({x}, {y}, {z})");
    }
    common::assert_validation_clean(ctx);
}

/// After upload_slices the image is a copy destination: make it sampled again.
fn make_sampled(ctx: &Context, image: &blinn::gpu::Image) {
    ctx.submit_and_wait("to sampled", |cmd| {
        let mut batch = blinn::gpu::BarrierBatch::default();
        batch.use_image(image, ImageUse::SampledByCompute, false);
        batch.record(ctx, cmd);
        Ok(())
    })
    .unwrap();
}

/// Linear filtering between texel centres is trilinear; outside 0..1 along w, repeat wraps,
/// clamp to edge holds the last slice and clamp to border gives the border colour (opaque
/// white; a one-channel format reads its red, (1, 0, 0, 1), as Vulkan substitutes the
/// components the format lacks). The filter's weights are quantized to the device's sub-texel precision (8 bits on
/// llvmpipe), so the trilinear value is checked within 3 / 256 of the values' range.
#[test]
fn the_third_axis_addresses_and_filters() {
    let ctx = common::validated_context();
    let data = volume("addressed volume", (4, 4, 4), VolumeFormat::R32F);
    let up = upload_volume(&ctx, &data, VolumeMips::None, ImageUse::SampledByCompute).unwrap();
    let at = |x: u32, y: u32, z: u32| value(x, y, z, 0);
    // Texel (i, j, k)'s centre is at ((i + 0.5) / 4, ...).
    let centre = |i: f32| (i + 0.5) / 4.0;
    let nearest = |w| sampler(&ctx, vk::Filter::NEAREST, w);
    let reads = [
        VolumeRead::Sample { at: Vec3::new(centre(1.0), centre(2.0), 1.3), lod: 0.0 },
        VolumeRead::Sample { at: Vec3::new(centre(1.0), centre(2.0), -0.2), lod: 0.0 },
    ];
    let repeat = read(&ctx, &up.image, &nearest(vk::SamplerAddressMode::REPEAT), &reads).unwrap();
    assert_eq!([repeat[0].x, repeat[1].x], [at(1, 2, 1), at(1, 2, 3)], "repeat: 1.3 -> slice 1, -0.2 -> slice 3");
    let edge = read(&ctx, &up.image, &nearest(vk::SamplerAddressMode::CLAMP_TO_EDGE), &reads).unwrap();
    assert_eq!([edge[0].x, edge[1].x], [at(1, 2, 3), at(1, 2, 0)], "clamp to edge");
    let border = read(&ctx, &up.image, &nearest(vk::SamplerAddressMode::CLAMP_TO_BORDER), &reads).unwrap();
    assert_eq!([border[0], border[1]], [Vec4::new(1.0, 0.0, 0.0, 1.0); 2], "clamp to border: opaque white");

    let linear = sampler(&ctx, vk::Filter::LINEAR, vk::SamplerAddressMode::CLAMP_TO_EDGE);
    let points = [Vec3::new(0.3, 0.55, 0.4), Vec3::new(0.61, 0.2, 0.7), Vec3::new(0.5, 0.5, 0.5)];
    let reads: Vec<VolumeRead> = points.iter().map(|&p| VolumeRead::Sample { at: p, lod: 0.0 }).collect();
    let got = read(&ctx, &up.image, &linear, &reads).unwrap();
    for (p, g) in points.iter().zip(&got) {
        let s = *p * 4.0 - 0.5;
        let (i, f) = (s.floor(), s - s.floor());
        let mut want = 0.0;
        for corner in 0..8u32 {
            let o = Vec3::new((corner & 1) as f32, ((corner >> 1) & 1) as f32, ((corner >> 2) & 1) as f32);
            let w = (o * f + (Vec3::ONE - o) * (Vec3::ONE - f)).element_product();
            let c = (i + o).clamp(Vec3::ZERO, Vec3::splat(3.0));
            want += w * at(c.x as u32, c.y as u32, c.z as u32);
        }
        assert!((g.x - want).abs() < 3.0 / 256.0, "trilinear at {p}: {} against {want}", g.x);
    }
    common::assert_validation_clean(ctx);
}

/// An 8x4x4 volume halves evenly down to 1x1x1 (a side at 1 stays 1), so the blitted chain
/// and the CPU box filter must agree texel for texel (to float rounding) at every level.
#[test]
fn the_blitted_3d_chain_equals_the_cpu_box_filter() {
    let ctx = common::validated_context();
    let data = volume("mipmapped volume", (8, 4, 4), VolumeFormat::R32F);
    let blitted = upload_volume(&ctx, &data, VolumeMips::Blit, ImageUse::SampledByCompute).unwrap();
    let cpu = upload_volume(&ctx, &data, VolumeMips::Cpu, ImageUse::SampledByCompute).unwrap();
    println!("R32F volume chain: {:?} with --mips blit", blitted.mips);
    assert_eq!(cpu.mips, VolumeMips::Cpu);
    assert_eq!((blitted.image.mip_levels(), cpu.image.mip_levels()), (4, 4));
    let chain = data.mip_chain();
    for level in 1..4 {
        let (a, b) = (fetch_all(&ctx, &blitted.image, level), fetch_all(&ctx, &cpu.image, level));
        let want = &chain[level as usize - 1].texels;
        assert_eq!(a.len(), want.len());
        for ((a, b), w) in a.iter().zip(&b).zip(want) {
            assert!((a.x - w).abs() < 1e-6 && (b.x - w).abs() < 1e-6, "level {level}: {} and {} against {w}", a.x, b.x);
        }
    }
    common::assert_validation_clean(ctx);
}

#[test]
fn a_1x1x1_volume_samples_its_one_value_everywhere() {
    let ctx = common::validated_context();
    let data = VolumeData::from_fn("one texel", (1, 1, 1), VolumeFormat::R16F, |_, _, _| [0.25; 4]);
    let up = upload_volume(&ctx, &data, VolumeMips::Blit, ImageUse::SampledByCompute).unwrap();
    assert_eq!(up.image.mip_levels(), 1);
    let linear = sampler(&ctx, vk::Filter::LINEAR, vk::SamplerAddressMode::REPEAT);
    let reads: Vec<VolumeRead> = [Vec3::ZERO, Vec3::splat(0.5), Vec3::new(7.3, -2.0, 0.99)]
        .map(|p| VolumeRead::Sample { at: p, lod: 0.0 })
        .to_vec();
    let got = read(&ctx, &up.image, &linear, &reads).unwrap();
    assert!(got.iter().all(|g| g.x == 0.25), "{got:?}");
    common::assert_validation_clean(ctx);
}
