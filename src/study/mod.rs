//! Accuracy-versus-time studies: the pieces `blinn study filtering|shading -o DIR` is built
//! from. [`metrics`] measures a render's error against a reference image (RMSE, PSNR, mean
//! FLIP); [`report`] writes a study's table as Markdown, CSV and JSON and its scatter plot as
//! SVG and PNG; [`machine_description`] names the GPU and CPU the numbers were measured on.

pub mod ao;
pub mod environment;
pub mod filtering;
pub mod hdr_format;
pub mod metrics;
pub mod mips;
pub mod noise;
pub mod normals;
pub mod pareto;
pub mod reflection;
pub mod report;
pub mod savings;
pub mod shading;
pub mod shadow_metrics;
pub mod shadows;
pub mod surface;
pub mod timing;
pub mod volume;

use crate::gpu::DeviceInfo;

/// `f` of 0..count on every core, in order: the f64 truths, one pixel per call.
pub fn per_pixel<T: Send>(count: usize, f: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = count.div_ceil(threads).max(1);
    let f = &f;
    std::thread::scope(|s| {
        let workers: Vec<_> = (0..count)
            .step_by(chunk)
            .map(|first| s.spawn(move || (first..(first + chunk).min(count)).map(f).collect::<Vec<_>>()))
            .collect();
        workers.into_iter().flat_map(|w| w.join().expect("a truth worker panicked")).collect()
    })
}

/// One line naming what a study ran on, for the report's machine line: the Vulkan device, its
/// driver, and the host CPU, e.g. `llvmpipe (LLVM 15.0.6, 256 bits), Mesa 22.3.6 (LLVM
/// 15.0.6); CPU: AMD EPYC 7B13, 2 cores`. The CPU comes from /proc/cpuinfo where there is one
/// (Linux; `unknown CPU` where there is none or it names no model). The core count is the
/// number of logical CPUs this process may use (`std::thread::available_parallelism`, which
/// follows affinity masks and cgroup quotas), else the processors /proc/cpuinfo lists.
pub fn machine_description(info: &DeviceInfo) -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let usable = std::thread::available_parallelism().ok().map(|n| n.get());
    describe(&info.name, &info.driver_info, &cpuinfo, usable)
}

/// The machine line from the device name, its driver info and the text of /proc/cpuinfo.
fn describe(name: &str, driver_info: &str, cpuinfo: &str, usable_cores: Option<usize>) -> String {
    let device = match (name.trim(), driver_info.trim()) {
        ("", "") => "unknown device".to_string(),
        (name, "") => name.to_string(),
        ("", driver) => driver.to_string(),
        (name, driver) => format!("{name}, {driver}"),
    };
    format!("{device}; CPU: {}", cpu_description(cpuinfo, usable_cores))
}

/// "MODEL, N cores" from the text of /proc/cpuinfo (empty when there is none) and the number
/// of usable cores when known.
fn cpu_description(cpuinfo: &str, usable_cores: Option<usize>) -> String {
    let field = |line: &str, key: &str| -> Option<String> {
        let (k, v) = line.split_once(':')?;
        (k.trim() == key && !v.trim().is_empty()).then(|| v.split_whitespace().collect::<Vec<_>>().join(" "))
    };
    // x86 says "model name"; some ARM kernels only give "Hardware" or "Model".
    let model = ["model name", "Hardware", "Model", "cpu model"]
        .iter()
        .find_map(|key| cpuinfo.lines().find_map(|line| field(line, key)))
        .unwrap_or_else(|| "unknown CPU".to_string());
    let listed = cpuinfo.lines().filter(|line| field(line, "processor").is_some()).count();
    let cores = usable_cores.unwrap_or(listed).max(1);
    format!("{model}, {cores} {}", if cores == 1 { "core" } else { "cores" })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpu_from_cpuinfo() {
        let text = "processor\t: 0\nmodel name\t: AMD EPYC  7B13 64-Core Processor\n\n\
                    processor\t: 1\nmodel name\t: AMD EPYC  7B13 64-Core Processor\n";
        assert_eq!(cpu_description(text, None), "AMD EPYC 7B13 64-Core Processor, 2 cores");
        assert_eq!(cpu_description(text, Some(1)), "AMD EPYC 7B13 64-Core Processor, 1 core");
    }

    #[test]
    fn cpu_without_cpuinfo_falls_back() {
        assert_eq!(cpu_description("", Some(8)), "unknown CPU, 8 cores");
        assert_eq!(cpu_description("", None), "unknown CPU, 1 core");
    }

    #[test]
    fn machine_line_names_device_driver_and_cpu() {
        let line = describe(
            "llvmpipe (LLVM 15.0.6, 256 bits)",
            "Mesa 22.3.6 (LLVM 15.0.6)",
            "processor\t: 0\nmodel name\t: Intel(R) Xeon(R) Processor\n",
            None,
        );
        assert_eq!(
            line,
            "llvmpipe (LLVM 15.0.6, 256 bits), Mesa 22.3.6 (LLVM 15.0.6); CPU: Intel(R) Xeon(R) Processor, 1 core"
        );
        assert_eq!(describe("", "", "", Some(2)).split(';').next(), Some("unknown device"));
    }
}
