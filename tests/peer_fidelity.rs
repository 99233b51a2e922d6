//! The wgpu replicas against wgpu's own frames (assets/peers/wgpu: its shadow, skybox and
//! mipmap examples at 1024x768 on Mesa 22.3.6 lavapipe, Rgba8UnormSrgb). A ratio of frame
//! times means something only if the pictures are the same scene: the object masks (pixels
//! that are not the background) must agree on at least 99% of the pixels, and the mean FLIP
//! between the frames must stay under a bound stated per replica.

mod common;

use blinn::scene::srgb::linear_to_srgb8;
use blinn::scene::Scene;
use blinn::settings::{Settings, ShadowFilter};
use std::path::PathBuf;

const WIDTH: u32 = 1024;
const HEIGHT: u32 = 768;

fn peer_frame(example: &str) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("assets/peers/wgpu")
        .join(example)
        .join("frame-llvmpipe-1024x768.png");
    let image = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).into_rgb8();
    assert_eq!(image.dimensions(), (WIDTH, HEIGHT), "{}", path.display());
    image.into_raw()
}

/// The settings the replicas are benchmarked with: wgpu's size, and for the shadow example
/// its 512x512 maps and hardware-bilinear comparison filter.
fn settings() -> Settings {
    Settings { width: WIDTH, height: HEIGHT, shadow_res: 512, shadows: ShadowFilter::Bilinear, ..Settings::default() }
}

/// The replica rendered as `blinn render` writes a PNG without tone mapping: sRGB8 RGB.
fn render_srgb8(scene: &Scene) -> Vec<u8> {
    let frame = common::render(scene, &settings());
    frame.rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]].map(linear_to_srgb8)).collect()
}

/// Pixels whose colour differs from `background`'s pixel by more than `tolerance` codes in
/// some channel.
fn mask(image: &[u8], background: &dyn Fn(usize) -> [u8; 3], tolerance: u8) -> Vec<bool> {
    image
        .chunks_exact(3)
        .enumerate()
        .map(|(i, p)| (0..3).any(|k| p[k].abs_diff(background(i)[k]) > tolerance))
        .collect()
}

/// (share of pixels whose mask agrees, object coverage of the peer, of the replica, mean FLIP).
fn compare(name: &str, peer: &[u8], replica: &[u8], peer_mask: &[bool], replica_mask: &[bool]) -> (f64, f64, f64, f64) {
    let n = peer_mask.len() as f64;
    let agree = peer_mask.iter().zip(replica_mask).filter(|(a, b)| a == b).count() as f64 / n;
    let coverage = |m: &[bool]| m.iter().filter(|&&x| x).count() as f64 / n;
    let flip = blinn::study::metrics::flip_mean_srgb8(replica, peer, WIDTH, HEIGHT);
    let (peer_cover, replica_cover) = (coverage(peer_mask), coverage(replica_mask));
    println!(
        "{name}: masks agree on {:.3}% of pixels; coverage wgpu {:.2}%, blinn {:.2}%; mean FLIP {flip:.4}",
        100.0 * agree,
        100.0 * peer_cover,
        100.0 * replica_cover
    );
    (agree, peer_cover, replica_cover, flip)
}

/// The examples clear to (0.1, 0.2, 0.3), linear.
fn wgpu_clear() -> [u8; 3] {
    [0.1f32, 0.2, 0.3].map(linear_to_srgb8)
}

/// The replica of `example` against wgpu's frame: masks from the pixels that differ from
/// `background` by more than `tolerance` codes must agree on 99%, and the mean FLIP must stay
/// under `flip_bound`.
fn assert_matches_peer(
    example: &str,
    replica: &[u8],
    background: &dyn Fn(usize) -> [u8; 3],
    tolerance: u8,
    flip_bound: f64,
) {
    let peer = peer_frame(example);
    let (agree, _, _, flip) =
        compare(example, &peer, replica, &mask(&peer, background, tolerance), &mask(replica, background, tolerance));
    assert!(agree >= 0.99, "{example}: masks agree on {agree}");
    assert!(flip < flip_bound, "{example}: mean FLIP {flip}");
}

#[test]
fn the_shadow_replica_is_wgpus_shadow_example() {
    let scene = blinn::scene::builtin::load("wgpu-shadow").unwrap();
    let clear = wgpu_clear();
    // Measured: 99.984% and 0.0268 (shadow edges: blinn's bias and 2x2 filter against wgpu's).
    assert_matches_peer("shadow", &render_srgb8(&scene), &|_| clear, 2, 0.04);
}

#[test]
fn the_skybox_replica_is_wgpus_skybox_example() {
    let scene = blinn::scene::builtin::load("wgpu-skybox").unwrap();
    // The sky is the cube seen along each pixel's ray: the replica without its model. A
    // pixel is the model's where the frame differs from that sky.
    let sky = render_srgb8(&Scene { instances: Vec::new(), ..scene.clone() });
    let sky_at = |i: usize| [sky[3 * i], sky[3 * i + 1], sky[3 * i + 2]];
    // Measured: 99.973% (coverage 4.98% both) and 0.0146.
    assert_matches_peer("skybox", &render_srgb8(&scene), &sky_at, 6, 0.025);
}

#[test]
fn the_mipmap_replica_is_wgpus_mipmap_example() {
    let scene = blinn::scene::builtin::load("wgpu-mipmap").unwrap();
    let clear = wgpu_clear();
    // Measured: 100.000% (coverage 70.63% both) and 0.0077.
    assert_matches_peer("mipmap", &render_srgb8(&scene), &|_| clear, 2, 0.015);
}
