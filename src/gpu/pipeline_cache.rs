//! The persistent pipeline cache: $XDG_CACHE_HOME/blinn (else ~/.cache/blinn), one file per
//! device and driver (vendor, device, driver version and the driver's pipelineCacheUUID in
//! the name), loaded when the context is made and written back when it is destroyed.
//!
//! A file is trusted only if it is whole and for this device: blinn's own header (magic,
//! length, FNV-1a hash of the data) must match, and so must the driver's header inside the
//! data (vendor, device, cache UUID), which Vulkan defines. Anything else (truncated,
//! corrupt, another driver's) is ignored and replaced, so a bad file costs one cold start and
//! never reaches the driver. Writes go to a temporary file renamed into place, so
//! concurrent processes never read half a file. BLINN_PIPELINE_CACHE=off disables it.

use ash::vk;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"BLNNPC01";
const HEADER: usize = 8 + 8 + 8;

/// What happened to the cache file, for `--timings`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CacheStatus {
    Disabled,
    /// No file yet (a cold start).
    Missing,
    Loaded {
        bytes: usize,
    },
    /// A file was there but not usable: why.
    Rejected(String),
}

fn fnv1a(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// The cache file for a device, or None when caching is off or there is no home.
pub fn path_for(props: &vk::PhysicalDeviceProperties) -> Option<PathBuf> {
    if std::env::var("BLINN_PIPELINE_CACHE").is_ok_and(|v| v == "off" || v == "0") {
        return None;
    }
    let base = std::env::var_os("XDG_CACHE_HOME")
        .filter(|v| !v.is_empty())
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cache")))?;
    let uuid: String = props.pipeline_cache_uuid.iter().map(|b| format!("{b:02x}")).collect();
    Some(base.join("blinn").join(format!(
        "pipelines-{:04x}-{:04x}-{:08x}-{uuid}.bin",
        props.vendor_id, props.device_id, props.driver_version
    )))
}

/// Wraps the driver's data in blinn's header.
pub fn encode(data: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER + data.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(data.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a(data).to_le_bytes());
    out.extend_from_slice(data);
    out
}

/// The driver's data from a file's bytes, if the file is whole and for this device.
pub fn decode<'a>(file: &'a [u8], props: &vk::PhysicalDeviceProperties) -> Result<&'a [u8], String> {
    if file.len() < HEADER || &file[..8] != MAGIC {
        return Err("not a blinn pipeline cache".into());
    }
    let length = u64::from_le_bytes(file[8..16].try_into().expect("8 bytes")) as usize;
    let hash = u64::from_le_bytes(file[16..24].try_into().expect("8 bytes"));
    let data = &file[HEADER..];
    if data.len() != length {
        return Err(format!("truncated: {} of {length} bytes", data.len()));
    }
    if fnv1a(data) != hash {
        return Err("corrupt: the hash does not match".into());
    }
    // Vulkan's header: length, version (1), vendor, device, the 16-byte cache UUID.
    if data.len() < 32 {
        return Err("too short for the driver's header".into());
    }
    let word = |i: usize| u32::from_le_bytes(data[i..i + 4].try_into().expect("4 bytes"));
    if word(4) != 1 || word(8) != props.vendor_id || word(12) != props.device_id {
        return Err("made by another device or driver".into());
    }
    if data[16..32] != props.pipeline_cache_uuid {
        return Err("made by another driver build".into());
    }
    Ok(data)
}

/// Reads the file for `props`; the data to seed the cache with, and what happened.
pub fn load(path: Option<&Path>, props: &vk::PhysicalDeviceProperties) -> (Vec<u8>, CacheStatus) {
    let Some(path) = path else { return (Vec::new(), CacheStatus::Disabled) };
    let Ok(file) = std::fs::read(path) else { return (Vec::new(), CacheStatus::Missing) };
    match decode(&file, props) {
        Ok(data) => (data.to_vec(), CacheStatus::Loaded { bytes: data.len() }),
        Err(why) => (Vec::new(), CacheStatus::Rejected(why)),
    }
}

/// Writes the driver's data for the next run (best effort: a cache that cannot be written
/// only costs the next start its speed).
pub fn save(path: &Path, data: &[u8]) {
    let Some(dir) = path.parent() else { return };
    if std::fs::create_dir_all(dir).is_err() {
        return;
    }
    let tmp = dir.join(format!(".pipelines.{}.tmp", std::process::id()));
    if std::fs::write(&tmp, encode(data)).is_ok() && std::fs::rename(&tmp, path).is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn props() -> vk::PhysicalDeviceProperties {
        vk::PhysicalDeviceProperties {
            vendor_id: 0x10005,
            device_id: 7,
            pipeline_cache_uuid: [3; 16],
            ..Default::default()
        }
    }

    fn driver_data(p: &vk::PhysicalDeviceProperties) -> Vec<u8> {
        let mut d = Vec::new();
        d.extend_from_slice(&32u32.to_le_bytes());
        d.extend_from_slice(&1u32.to_le_bytes());
        d.extend_from_slice(&p.vendor_id.to_le_bytes());
        d.extend_from_slice(&p.device_id.to_le_bytes());
        d.extend_from_slice(&p.pipeline_cache_uuid);
        d.extend_from_slice(b"pipelines");
        d
    }

    #[test]
    fn a_whole_file_for_this_device_round_trips() {
        let p = props();
        let data = driver_data(&p);
        assert_eq!(decode(&encode(&data), &p).unwrap(), &data[..]);
    }

    #[test]
    fn truncated_corrupt_and_foreign_files_are_rejected() {
        let p = props();
        let file = encode(&driver_data(&p));
        assert!(decode(&file[..file.len() - 1], &p).unwrap_err().contains("truncated"));
        let mut flipped = file.clone();
        *flipped.last_mut().unwrap() ^= 1;
        assert!(decode(&flipped, &p).unwrap_err().contains("corrupt"));
        assert!(decode(b"garbage", &p).is_err());
        let other = vk::PhysicalDeviceProperties { device_id: 8, ..p };
        assert!(decode(&encode(&driver_data(&other)), &p).unwrap_err().contains("another device"));
        let newer = vk::PhysicalDeviceProperties { pipeline_cache_uuid: [4; 16], ..p };
        assert!(decode(&encode(&driver_data(&newer)), &p).unwrap_err().contains("driver build"));
    }
}
