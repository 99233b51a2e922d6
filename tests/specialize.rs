//! gpu::specialize, which freezes a pipeline's specialization constants into its SPIR-V and
//! takes out the branches they decide: checked by the SPIR-V tools' validator (spirv-val,
//! spirv-as and spirv-dis from Debian's spirv-tools, which scripts/install-deps installs), on
//! a small module written here and on every shader blinn embeds, and against renders made
//! without it (BLINN_SPECIALIZE=off), which must be the same to the bit.

mod common;

use blinn::gpu::specialize::specialize;
use blinn::gpu::spirv::{op, Module, DECORATION_SPEC_ID};
use std::path::Path;
use std::process::Command;

fn words(bytes: &[u8]) -> Vec<u32> {
    bytes.chunks_exact(4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect()
}

fn bytes(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

fn tool(name: &str, args: &[&str]) -> std::process::Output {
    Command::new(name).args(args).output().unwrap_or_else(|e| {
        panic!("running {name} failed ({e}); it comes with Debian's spirv-tools: scripts/install-deps test")
    })
}

/// spirv-val's complaint about `words`, or None where it finds the module valid.
fn validator_complaint(words: &[u32], dir: &Path, name: &str) -> Option<String> {
    let path = dir.join(format!("{name}.spv"));
    std::fs::write(&path, bytes(words)).unwrap();
    let run = tool("spirv-val", &["--target-env", "vulkan1.3", path.to_str().unwrap()]);
    (!run.status.success()).then(|| String::from_utf8_lossy(&run.stderr).into_owned())
}

fn assemble(text: &str, dir: &Path) -> Vec<u32> {
    let (source, out) = (dir.join("module.spvasm"), dir.join("module.spv"));
    std::fs::write(&source, text).unwrap();
    let run = tool("spirv-as", &["--target-env", "spv1.5", source.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(run.status.success(), "spirv-as: {}", String::from_utf8_lossy(&run.stderr));
    words(&std::fs::read(&out).unwrap())
}

fn disassemble(words: &[u32], dir: &Path) -> String {
    let path = dir.join("out.spv");
    std::fs::write(&path, bytes(words)).unwrap();
    let run = tool("spirv-dis", &["--raw-id", "--no-header", path.to_str().unwrap()]);
    assert!(run.status.success(), "spirv-dis: {}", String::from_utf8_lossy(&run.stderr));
    String::from_utf8_lossy(&run.stdout).into_owned()
}

/// The start of both hand-written modules: a compute shader that writes a private variable,
/// `%out`, with the types and the constants 0 and 111 both use.
const HEADER: &str = r#"
               OpCapability Shader
               OpMemoryModel Logical GLSL450
               OpEntryPoint GLCompute %main "main" %out
               OpExecutionMode %main LocalSize 1 1 1
"#;
const TYPES: &str = r#"
       %void = OpTypeVoid
         %fn = OpTypeFunction %void
       %bool = OpTypeBool
       %uint = OpTypeInt 32 0
        %ptr = OpTypePointer Private %uint
        %out = OpVariable %ptr Private
     %u_zero = OpConstant %uint 0
      %u_111 = OpConstant %uint 111
"#;

/// A module from its (names, decorations) and the rest: constants, then the function.
fn module_text((annotations, rest): (&str, &str)) -> String {
    format!("{HEADER}{annotations}{TYPES}{rest}")
}

/// A compute shader with an `if` on a boolean constant, whose merge block has an OpPhi, and a
/// switch on an integer one. Each way writes a marker constant (111, 222; 7, 8, 9).
const BRANCHES: (&str, &str) = (
    r#"
               OpName %then "then"
               OpName %sum "sum"
               OpDecorate %flag SpecId 3
               OpDecorate %mode SpecId 4
"#,
    r#"
      %u_222 = OpConstant %uint 222
        %u_7 = OpConstant %uint 7
        %u_8 = OpConstant %uint 8
        %u_9 = OpConstant %uint 9
       %flag = OpSpecConstantTrue %bool
   %not_flag = OpSpecConstantOp %bool LogicalNot %flag
       %mode = OpSpecConstant %uint 1
       %main = OpFunction %void None %fn
      %entry = OpLabel
               OpSelectionMerge %merge None
               OpBranchConditional %not_flag %then %else
       %then = OpLabel
        %sum = OpIAdd %uint %u_111 %u_zero
               OpBranch %merge
       %else = OpLabel
    %product = OpIMul %uint %u_222 %u_zero
               OpBranch %merge
      %merge = OpLabel
     %picked = OpPhi %uint %sum %then %product %else
               OpStore %out %picked
               OpSelectionMerge %done None
               OpSwitch %mode %other 1 %one 2 %two
        %one = OpLabel
               OpStore %out %u_7
               OpBranch %done
        %two = OpLabel
               OpStore %out %u_8
               OpBranch %done
      %other = OpLabel
               OpStore %out %u_9
               OpBranch %done
       %done = OpLabel
               OpReturn
               OpFunctionEnd
"#,
);

#[test]
fn a_decided_branch_loses_its_other_way_and_the_phi_its_pair() {
    let dir = common::scratch_dir("specialize-branches");
    let module = assemble(&module_text(BRANCHES), &dir);
    assert_eq!(validator_complaint(&module, &dir, "original"), None);
    // flag = true: `not_flag` is false, so the `else` way (222) is taken; mode = 2.
    let out = specialize(&module, &[(3, 1), (4, 2)]).expect("a module");
    assert_eq!(validator_complaint(&out, &dir, "taken-else"), None);
    let text = disassemble(&out, &dir);
    assert!(!text.contains("SpecId") && !text.contains("OpSpecConstant"), "every constant frozen:\n{text}");
    assert!(text.contains("OpIMul") && !text.contains("OpIAdd"), "the `then` block went:\n{text}");
    assert!(!text.contains("\"then\"") && !text.contains("\"sum\""), "the removed ids' names went:\n{text}");
    let phi = text.lines().find(|l| l.contains("OpPhi")).expect("the phi stays");
    assert_eq!(phi.split_whitespace().count(), 6, "one (value, parent) pair left: {phi}");
    let switch = text.lines().find(|l| l.contains("OpSwitch")).expect("the switch stays, as a default");
    assert_eq!(switch.split_whitespace().count(), 3, "{switch}");
    let stores: Vec<&str> = text.lines().filter(|l| l.contains("OpStore")).collect();
    assert_eq!(stores.len(), 2, "the phi's store and case 2's: {stores:?}");

    // The defaults: flag true again, mode 1; and the other way round with flag false and a
    // mode no case names (the default, 9).
    let defaults = specialize(&module, &[]).unwrap();
    assert_eq!(validator_complaint(&defaults, &dir, "defaults"), None);
    let other = specialize(&module, &[(3, 0), (4, 5)]).unwrap();
    assert_eq!(validator_complaint(&other, &dir, "taken-then"), None);
    let text = disassemble(&other, &dir);
    assert!(text.contains("OpIAdd") && !text.contains("OpIMul"), "the `else` block went:\n{text}");
    assert_eq!(text.lines().filter(|l| l.contains("OpStore")).count(), 2, "{text}");
}

/// A loop with a constant condition in its header, a selection and a conditional break on
/// the negated constant. The header's branch stays as it is; with the flag false the
/// continue target becomes unreachable, which the rewrite does not handle: the function
/// stays as compiled.
const LOOP: (&str, &str) = (
    r#"
               OpDecorate %flag SpecId 3
"#,
    r#"
        %u_1 = OpConstant %uint 1
       %flag = OpSpecConstantTrue %bool
   %not_flag = OpSpecConstantOp %bool LogicalNot %flag
       %main = OpFunction %void None %fn
      %entry = OpLabel
               OpBranch %header
     %header = OpLabel
          %i = OpPhi %uint %u_zero %entry %next %continue
               OpLoopMerge %exit %continue None
               OpBranchConditional %flag %body %exit
       %body = OpLabel
               OpSelectionMerge %after None
               OpBranchConditional %not_flag %skip %after
       %skip = OpLabel
               OpStore %out %u_111
               OpBranch %after
      %after = OpLabel
               OpBranchConditional %not_flag %exit %continue
   %continue = OpLabel
       %next = OpIAdd %uint %i %u_1
               OpBranch %header
       %exit = OpLabel
               OpReturn
               OpFunctionEnd
"#,
);

#[test]
fn loop_headers_stay_and_an_unreachable_continue_target_leaves_the_function_as_it_was() {
    let dir = common::scratch_dir("specialize-loop");
    let module = assemble(&module_text(LOOP), &dir);
    assert_eq!(validator_complaint(&module, &dir, "original"), None);

    let flag_true = specialize(&module, &[(3, 1)]).unwrap();
    assert_eq!(validator_complaint(&flag_true, &dir, "flag-true"), None);
    let text = disassemble(&flag_true, &dir);
    assert!(text.contains("OpLoopMerge"), "the loop stays:\n{text}");
    assert!(!text.contains("OpStore"), "the store behind the false `if` went:\n{text}");
    assert_eq!(text.matches("OpBranchConditional").count(), 1, "only the header's stays:\n{text}");

    let flag_false = specialize(&module, &[(3, 0)]).unwrap();
    assert_eq!(validator_complaint(&flag_false, &dir, "flag-false"), None);
    let text = disassemble(&flag_false, &dir);
    assert!(!text.contains("SpecId"), "the constant is frozen all the same:\n{text}");
    assert!(text.contains("OpStore") && text.contains("OpIAdd"), "the function as compiled:\n{text}");
    assert_eq!(text.matches("OpBranchConditional").count(), 3, "{text}");
}

#[test]
fn words_that_are_no_module_are_refused() {
    assert_eq!(specialize(&[1, 2, 3], &[]), None);
    assert_eq!(specialize(&[0x0723_0203, 0x0001_0500, 0, 9, 0, 0x0005_0000], &[]), None);
}

/// The spec ids a module declares, each with whether it sizes an array (so must be at
/// least 1).
fn spec_ids(words: &[u32]) -> Vec<(u32, bool)> {
    const TYPE_ARRAY: u16 = 28;
    let module = Module::parse(words).expect("an embedded module parses");
    let lengths: Vec<u32> =
        module.instructions.iter().filter(|i| i.opcode == TYPE_ARRAY).map(|&i| module.operand(i, 2)).collect();
    module
        .instructions
        .iter()
        .filter(|&&i| i.opcode == op::DECORATE && module.operand(i, 1) == DECORATION_SPEC_ID)
        .map(|&i| (module.operand(i, 2), lengths.contains(&module.operand(i, 0))))
        .collect()
}

#[test]
fn every_embedded_shader_specializes_to_a_valid_module() {
    use blinn::shaders as s;
    let dir = common::scratch_dir("specialize-embedded");
    let mut modules: Vec<(String, &[u8])> = Vec::new();
    for (name, table) in [
        ("forward.frag", s::FORWARD_FRAG),
        ("forward.vert", s::FORWARD_VERT),
        ("skybox.frag", s::SKYBOX_FRAG),
        ("volume.comp", s::VOLUME_COMP),
    ] {
        modules.extend(table.iter().map(|(macros, spirv)| (format!("{name} {macros:?}"), *spirv)));
    }
    for (name, spirv) in [
        ("forward.tesc", s::FORWARD_TESC),
        ("forward.tese", s::FORWARD_TESE),
        ("shadow.vert", s::SHADOW_VERT),
        ("shadow_displaced.vert", s::SHADOW_DISPLACED_VERT),
        ("shadow.tese", s::SHADOW_TESE),
        ("skybox.vert", s::SKYBOX_VERT),
        ("ssao.comp", s::SSAO_COMP),
        ("ssao_blur.comp", s::SSAO_BLUR_COMP),
        ("solid_bake.comp", s::SOLID_BAKE_COMP),
        ("volume_occupancy.comp", s::VOLUME_OCCUPANCY_COMP),
        ("env_convert.comp", s::ENV_CONVERT_COMP),
    ] {
        modules.push((name.to_string(), spirv));
    }
    let mut pruned = 0;
    let mut forward_fragments = 0;
    for (index, (name, spirv)) in modules.iter().enumerate() {
        let original = words(spirv);
        let ids = spec_ids(&original);
        // Each module under one of four sets of values, in turn: the defaults, all 0, all 1,
        // and small values that differ per constant; an array's length is at least 1.
        let value = |(id, length): (u32, bool), v: u32| (id, if length { v.max(1) } else { v });
        let values: Vec<(u32, u32)> = match index % 4 {
            0 => Vec::new(),
            1 => ids.iter().map(|&c| value(c, 0)).collect(),
            2 => ids.iter().map(|&c| value(c, 1)).collect(),
            _ => ids.iter().map(|&c| value(c, (c.0 * 7 + index as u32) % 5)).collect(),
        };
        let out = specialize(&original, &values).expect("an embedded module parses");
        if let Some(complaint) = validator_complaint(&out, &dir, "embedded") {
            panic!("{name} with {values:?}: spirv-val: {complaint}");
        }
        assert!(spec_ids(&out).is_empty(), "{name}: every constant is 32-bit or boolean, so all are frozen");
        if name.starts_with("forward.frag") {
            forward_fragments += 1;
            pruned += usize::from(out.len() < original.len());
        }
    }
    assert_eq!(forward_fragments, s::FORWARD_FRAG.len());
    assert_eq!(pruned, forward_fragments, "every forward fragment variant has code some constant decides");
}

/// The pixels of a render of `args` at 64x36, with specializing on or off.
fn render(args: &[&str], specialize: bool, dir: &Path, name: &str) -> Vec<f32> {
    let out = dir.join(format!("{name}-{specialize}.exr"));
    let run = Command::new(env!("CARGO_BIN_EXE_blinn"))
        .args(["render"])
        .args(args)
        .args(["--width", "64", "--height", "36", "-o", out.to_str().unwrap()])
        .env("BLINN_VALIDATION", "1")
        .env("BLINN_SPECIALIZE", if specialize { "on" } else { "off" })
        .env("XDG_RUNTIME_DIR", std::env::temp_dir())
        .output()
        .expect("running blinn");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "blinn render {args:?}: {stderr}");
    assert!(!stderr.contains("[vulkan"), "validation spoke:\n{stderr}");
    image::open(&out).expect("reading the EXR").to_rgba32f().into_raw()
}

#[test]
fn renders_are_the_same_to_the_bit_with_and_without_specializing() {
    let dir = common::scratch_dir("specialize-renders");
    let cases: [&[&str]; 11] = [
        &["builtin:default"],
        &["builtin:sphere", "--shading", "gouraud"],
        &["builtin:sphere", "--shading", "flat"],
        &["builtin:checkerboard", "--filter", "ewa"],
        &["builtin:shadows", "--shadows", "pcss"],
        &["builtin:mirror"],
        &["builtin:bumps"],
        &["builtin:marble"],
        &["builtin:ao", "--ao", "ssao"],
        &["builtin:volume"],
        &["builtin:wgpu-skybox"],
    ];
    for (i, args) in cases.iter().enumerate() {
        let name = format!("case{i}");
        let (on, off) = (render(args, true, &dir, &name), render(args, false, &dir, &name));
        let differing = on.iter().zip(&off).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
        assert_eq!(differing, 0, "blinn render {args:?}: {differing} of {} channels differ", on.len());
    }
}
