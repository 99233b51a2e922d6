//! A pipeline's specialization constants frozen into its SPIR-V before the driver sees it,
//! and the branches they decide taken out.
//!
//! Why: Mesa 22.3's lavapipe translates a module's whole body to NIR and runs its first
//! passes over all of it before the constants fold, so code behind a constant that is false
//! still costs pipeline creation. builtin:default's forward pipeline: its fragment shader is
//! 146 KB of SPIR-V of which the scene's constants leave 84 KB, and its vertex shader 106
//! of which they leave 9; docs/performance.md has the times.
//!
//! What it does, all of it plain rewriting that keeps the module valid:
//! 1. Every 32-bit or boolean OpSpecConstant becomes an OpConstant of the value the
//!    pipeline gives it (or its default), and its SpecId decoration goes. Spec-constant
//!    operations on known values are folded the same way; others stay (their operands are
//!    now constants, which is allowed).
//! 2. A conditional branch on a known value becomes an unconditional branch to where the
//!    value goes, and its selection's merge instruction goes with it; a switch on a known
//!    value keeps only that target, as its default. Loop headers are left as they are.
//! 3. Blocks no longer reachable from the function's entry are removed; an unreachable merge
//!    block stays as OpLabel + OpUnreachable, as the structured-control-flow rules require;
//!    OpPhi keeps only the pairs of its remaining predecessors; names and decorations of
//!    removed ids go.
//!
//! Where a function holds something this does not handle (an unreachable continue target, a
//! switch that falls through into a case it would drop, a 64-bit switch), that function, or
//! that switch, is left as it was: the result is never wrong, only less pruned. Every test
//! that creates a pipeline does so under the validation layer, which validates the module.

use super::spirv::{op, Instruction, Module, DECORATION_SPEC_ID};
use std::collections::{HashMap, HashSet};

/// The module of `words` with the constants `values` ((constant id, 32-bit value)) frozen
/// and the branches they decide removed; None where the words are not a module.
pub fn specialize(words: &[u32], values: &[(u32, u32)]) -> Option<Vec<u32>> {
    let mut module = Module::parse(words)?;
    let constants = freeze(&mut module, &values.iter().copied().collect());
    if !has_capability(&module, CAPABILITY_INT64) && prune_functions(&mut module, &constants) {
        drop_debug_of_removed_ids(&mut module);
    }
    Some(module.words())
}

const OP_CAPABILITY: u16 = 17;
const CAPABILITY_INT64: u32 = 11;

fn has_capability(module: &Module, capability: u32) -> bool {
    module.instructions.iter().any(|i| i.opcode == OP_CAPABILITY && i.operand(0) == capability)
}

/// The values of the constants the module defines at global scope, after freezing.
#[derive(Default)]
struct Constants {
    bools: HashMap<u32, bool>,
    /// 32-bit integers, as their bits.
    ints: HashMap<u32, u32>,
}

/// Step 1: spec constants become constants; folded spec-constant operations too.
fn freeze(module: &mut Module, given: &HashMap<u32, u32>) -> Constants {
    let mut spec_ids = HashMap::new();
    let (mut bool_types, mut int32_types, mut float32_types) = (HashSet::new(), HashSet::new(), HashSet::new());
    for i in &module.instructions {
        match i.opcode {
            op::DECORATE if i.operand(1) == DECORATION_SPEC_ID => {
                spec_ids.insert(i.operand(0), i.operand(2));
            }
            op::TYPE_BOOL => {
                bool_types.insert(i.operand(0));
            }
            op::TYPE_INT if i.operand(1) == 32 => {
                int32_types.insert(i.operand(0));
            }
            op::TYPE_FLOAT if i.operand(1) == 32 => {
                float32_types.insert(i.operand(0));
            }
            _ => {}
        }
    }
    let value_of = |id: u32| spec_ids.get(&id).and_then(|spec| given.get(spec)).copied();
    let mut constants = Constants::default();
    let mut frozen = HashSet::new();
    for i in &mut module.instructions {
        let (ty, id) = (i.operand(0), i.operand(1));
        match i.opcode {
            op::CONSTANT_TRUE | op::CONSTANT_FALSE => {
                constants.bools.insert(id, i.opcode == op::CONSTANT_TRUE);
            }
            op::CONSTANT if int32_types.contains(&ty) => {
                constants.ints.insert(id, i.operand(2));
            }
            op::SPEC_CONSTANT_TRUE | op::SPEC_CONSTANT_FALSE => {
                let value = value_of(id).map_or(i.opcode == op::SPEC_CONSTANT_TRUE, |v| v != 0);
                *i = bool_constant(ty, id, value);
                constants.bools.insert(id, value);
                frozen.insert(id);
            }
            op::SPEC_CONSTANT
                if i.operands.len() == 3 && (int32_types.contains(&ty) || float32_types.contains(&ty)) =>
            {
                let value = value_of(id).unwrap_or(i.operand(2));
                *i = Instruction::new(op::CONSTANT, vec![ty, id, value]);
                if int32_types.contains(&ty) {
                    constants.ints.insert(id, value);
                }
                frozen.insert(id);
            }
            op::SPEC_CONSTANT_OP => {
                let folded = fold(i.operand(2), &i.operands[3.min(i.operands.len())..], &constants);
                match folded {
                    Some(Value::Bool(b)) if bool_types.contains(&ty) => {
                        *i = bool_constant(ty, id, b);
                        constants.bools.insert(id, b);
                    }
                    Some(Value::Int(n)) if int32_types.contains(&ty) => {
                        *i = Instruction::new(op::CONSTANT, vec![ty, id, n]);
                        constants.ints.insert(id, n);
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    module.instructions.retain(|i| {
        !(i.opcode == op::DECORATE && i.operand(1) == DECORATION_SPEC_ID && frozen.contains(&i.operand(0)))
    });
    constants
}

fn bool_constant(ty: u32, id: u32, value: bool) -> Instruction {
    Instruction::new(if value { op::CONSTANT_TRUE } else { op::CONSTANT_FALSE }, vec![ty, id])
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Value {
    Bool(bool),
    Int(u32),
}

/// The value of OpSpecConstantOp's operation `opcode` on `operands`, where they are known
/// and the operation is one of the scalar ones below; None otherwise (and for a division by
/// zero, which SPIR-V leaves undefined).
fn fold(opcode: u32, operands: &[u32], constants: &Constants) -> Option<Value> {
    let b = |k: usize| operands.get(k).and_then(|id| constants.bools.get(id)).copied();
    let n = |k: usize| operands.get(k).and_then(|id| constants.ints.get(id)).copied();
    let s = |k: usize| n(k).map(|v| v as i32);
    let int = |v: u32| Some(Value::Int(v));
    let boolean = |v: bool| Some(Value::Bool(v));
    match opcode {
        // SNegate, Not
        126 => int(s(0)?.wrapping_neg() as u32),
        200 => int(!n(0)?),
        // IAdd, ISub, IMul, UDiv, SDiv, UMod
        128 => int(n(0)?.wrapping_add(n(1)?)),
        130 => int(n(0)?.wrapping_sub(n(1)?)),
        132 => int(n(0)?.wrapping_mul(n(1)?)),
        134 => int(n(0)?.checked_div(n(1)?)?),
        135 => int(s(0)?.checked_div(s(1)?)? as u32),
        137 => int(n(0)?.checked_rem(n(1)?)?),
        // ShiftRightLogical, ShiftRightArithmetic, ShiftLeftLogical (a shift of 32 or more
        // is undefined: left alone)
        194 => int(n(0)?.checked_shr(n(1)?)?),
        195 => int(s(0)?.checked_shr(n(1)?)? as u32),
        196 => int(n(0)?.checked_shl(n(1)?)?),
        // BitwiseOr, BitwiseXor, BitwiseAnd
        197 => int(n(0)? | n(1)?),
        198 => int(n(0)? ^ n(1)?),
        199 => int(n(0)? & n(1)?),
        // LogicalEqual, LogicalNotEqual, LogicalOr, LogicalAnd, LogicalNot
        164 => boolean(b(0)? == b(1)?),
        165 => boolean(b(0)? != b(1)?),
        166 => boolean(b(0)? || b(1)?),
        167 => boolean(b(0)? && b(1)?),
        168 => boolean(!b(0)?),
        // Select, of integers or of booleans
        169 => {
            let pick = if b(0)? { 1 } else { 2 };
            n(pick).map(Value::Int).or_else(|| b(pick).map(Value::Bool))
        }
        // IEqual, INotEqual, UGreaterThan, SGreaterThan, UGreaterThanEqual,
        // SGreaterThanEqual, ULessThan, SLessThan, ULessThanEqual, SLessThanEqual
        170 => boolean(n(0)? == n(1)?),
        171 => boolean(n(0)? != n(1)?),
        172 => boolean(n(0)? > n(1)?),
        173 => boolean(s(0)? > s(1)?),
        174 => boolean(n(0)? >= n(1)?),
        175 => boolean(s(0)? >= s(1)?),
        176 => boolean(n(0)? < n(1)?),
        177 => boolean(s(0)? < s(1)?),
        178 => boolean(n(0)? <= n(1)?),
        179 => boolean(s(0)? <= s(1)?),
        _ => None,
    }
}

/// One block: its instructions, OpLabel first and the terminator last.
struct Block {
    instructions: Vec<Instruction>,
}

impl Block {
    fn label(&self) -> u32 {
        self.instructions[0].operand(0)
    }

    fn terminator(&self) -> &Instruction {
        self.instructions.last().expect("a block has a label and a terminator")
    }

    /// The OpSelectionMerge or OpLoopMerge before the terminator, if any.
    fn merge(&self) -> Option<&Instruction> {
        let n = self.instructions.len();
        (n >= 3)
            .then(|| &self.instructions[n - 2])
            .filter(|i| i.opcode == op::SELECTION_MERGE || i.opcode == op::LOOP_MERGE)
    }

    /// The blocks the terminator can branch to (a 32-bit OpSwitch's literals are one word).
    fn successors(&self) -> Vec<u32> {
        let t = self.terminator();
        match t.opcode {
            op::BRANCH => vec![t.operand(0)],
            op::BRANCH_CONDITIONAL => vec![t.operand(1), t.operand(2)],
            op::SWITCH => std::iter::once(t.operand(1)).chain(t.operands.iter().skip(3).step_by(2).copied()).collect(),
            _ => Vec::new(),
        }
    }
}

/// Steps 2 and 3 for every function; whether any block went.
fn prune_functions(module: &mut Module, constants: &Constants) -> bool {
    let mut changed = false;
    let mut out = Vec::with_capacity(module.instructions.len());
    let mut body: Option<Vec<Instruction>> = None;
    for i in std::mem::take(&mut module.instructions) {
        match (i.opcode, body.as_mut()) {
            (op::FUNCTION, None) => body = Some(vec![i]),
            (op::FUNCTION_END, Some(_)) => {
                let mut function = body.take().expect("inside a function");
                function.push(i);
                if let Some(pruned) = prune_function(&function, constants) {
                    function = pruned;
                    changed = true;
                }
                out.extend(function);
            }
            (_, Some(function)) => function.push(i),
            (_, None) => out.push(i),
        }
    }
    if let Some(unfinished) = body {
        out.extend(unfinished);
    }
    module.instructions = out;
    changed
}

/// The function (OpFunction to OpFunctionEnd) with its decided branches taken out, or None
/// where nothing changed or it holds a case this does not handle.
fn prune_function(function: &[Instruction], constants: &Constants) -> Option<Vec<Instruction>> {
    let first_label = function.iter().position(|i| i.opcode == op::LABEL)?;
    let (head, rest) = function.split_at(first_label);
    let (end, rest) = rest.split_last()?;
    let mut blocks: Vec<Block> = Vec::new();
    for i in rest {
        if i.opcode == op::LABEL {
            blocks.push(Block { instructions: Vec::new() });
        }
        blocks.last_mut()?.instructions.push(i.clone());
    }
    let mut predecessors: HashMap<u32, Vec<u32>> = HashMap::new();
    for b in &blocks {
        for s in b.successors() {
            predecessors.entry(s).or_default().push(b.label());
        }
    }
    let mut decided = false;
    for b in &mut blocks {
        decided |= decide_branch(b, constants, &predecessors);
    }
    if !decided {
        return None;
    }
    let successors: HashMap<u32, Vec<u32>> = blocks.iter().map(|b| (b.label(), b.successors())).collect();
    let mut reachable = HashSet::from([blocks[0].label()]);
    let mut stack = vec![blocks[0].label()];
    while let Some(label) = stack.pop() {
        for &s in successors.get(&label).map(Vec::as_slice).unwrap_or(&[]) {
            if reachable.insert(s) {
                stack.push(s);
            }
        }
    }
    // Merge blocks that reachable headers name stay, as OpUnreachable; a continue target
    // that became unreachable would need its back edge rebuilt: not handled.
    let mut kept_as_unreachable = HashSet::new();
    for b in blocks.iter().filter(|b| reachable.contains(&b.label())) {
        match b.merge() {
            Some(m) if m.opcode == op::LOOP_MERGE => {
                if !reachable.contains(&m.operand(1)) {
                    return None;
                }
                kept_as_unreachable.insert(m.operand(0));
            }
            Some(m) => {
                kept_as_unreachable.insert(m.operand(0));
            }
            None => {}
        }
    }
    kept_as_unreachable.retain(|label| !reachable.contains(label));
    let mut out: Vec<Instruction> = head.to_vec();
    for b in blocks {
        let label = b.label();
        if reachable.contains(&label) {
            out.extend(b.instructions.into_iter().map(|i| {
                if i.opcode != op::PHI {
                    return i;
                }
                let from_live_edge = |parent: u32| {
                    reachable.contains(&parent) && successors.get(&parent).is_some_and(|s| s.contains(&label))
                };
                let mut operands = i.operands[..2].to_vec();
                for pair in i.operands[2..].chunks_exact(2) {
                    if from_live_edge(pair[1]) {
                        operands.extend_from_slice(pair);
                    }
                }
                Instruction::new(op::PHI, operands)
            }));
        } else if kept_as_unreachable.contains(&label) {
            out.push(b.instructions[0].clone());
            out.push(Instruction::new(op::UNREACHABLE, Vec::new()));
        }
    }
    out.push(end.clone());
    Some(out)
}

/// Step 2 for one block; whether its terminator changed.
fn decide_branch(block: &mut Block, constants: &Constants, predecessors: &HashMap<u32, Vec<u32>>) -> bool {
    let merge = block.merge().cloned();
    if merge.as_ref().is_some_and(|m| m.opcode == op::LOOP_MERGE) {
        return false;
    }
    let merge_label = merge.map(|m| m.operand(0));
    let label = block.label();
    let t = block.terminator().clone();
    let replacement: Option<(Instruction, bool)> = match t.opcode {
        op::BRANCH_CONDITIONAL => {
            let Some(&value) = constants.bools.get(&t.operand(0)) else { return false };
            let (taken, dead) = if value { (t.operand(1), t.operand(2)) } else { (t.operand(2), t.operand(1)) };
            // Without its other way the selection is no construct: the taken way becomes an
            // unconditional branch inside the enclosing one. A selection's own blocks leave it
            // only through its merge, so nothing else named the merge as this header's.
            (taken != dead).then(|| (Instruction::new(op::BRANCH, vec![taken]), merge_label.is_some()))
        }
        op::SWITCH => {
            let (Some(m), Some(&value)) = (merge_label, constants.ints.get(&t.operand(0))) else { return false };
            if t.operands.len() < 2 || t.operands.len() % 2 != 0 {
                return false;
            }
            let default = t.operand(1);
            let cases: Vec<(u32, u32)> = t.operands[2..].chunks_exact(2).map(|c| (c[0], c[1])).collect();
            let taken = cases.iter().find(|(literal, _)| *literal == value).map_or(default, |&(_, target)| target);
            // One default, the taken target: no edge that was not there before (the merge's
            // OpPhi would need a pair for it). A case reached from anywhere but this switch
            // (a fall-through) must stay a case, so such a switch stays as it is.
            let dropped = std::iter::once(default).chain(cases.iter().map(|&(_, target)| target));
            let reached_elsewhere =
                |target: u32| predecessors.get(&target).is_some_and(|p| p.iter().any(|&b| b != label));
            if cases.is_empty() || dropped.filter(|&d| d != taken && d != m).any(reached_elsewhere) {
                return false;
            }
            Some((Instruction::new(op::SWITCH, vec![t.operand(0), taken]), false))
        }
        _ => None,
    };
    let Some((terminator, drop_merge)) = replacement else { return false };
    if terminator == t {
        return false;
    }
    let n = block.instructions.len();
    block.instructions[n - 1] = terminator;
    if drop_merge {
        block.instructions.remove(n - 2);
    }
    true
}

/// Names and decorations whose target no remaining instruction defines.
fn drop_debug_of_removed_ids(module: &mut Module) {
    const TARGETING: [u16; 6] =
        [op::NAME, op::MEMBER_NAME, op::DECORATE, op::MEMBER_DECORATE, op::DECORATE_ID, op::DECORATE_STRING];
    // Every id in the first two operands of the other instructions: each result id is among
    // them (after a result type or without one), so nothing still defined loses its name or
    // decoration; a removed id appears in none of them, since nothing that remains uses it.
    let mentioned: HashSet<u32> = module
        .instructions
        .iter()
        .filter(|i| !TARGETING.contains(&i.opcode))
        .flat_map(|i| i.operands.iter().take(2).copied())
        .collect();
    module.instructions.retain(|i| !TARGETING.contains(&i.opcode) || mentioned.contains(&i.operand(0)));
}
