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
use std::collections::HashMap;

/// The module of `words` with the constants `values` ((constant id, 32-bit value)) frozen
/// and the branches they decide removed; None where the words are not a module (or claim
/// more ids than a shader of blinn's could have).
pub fn specialize(words: &[u32], values: &[(u32, u32)]) -> Option<Vec<u32>> {
    let mut module = Module::parse(words)?;
    if module.bound() > MAX_BOUND {
        return None;
    }
    let constants = freeze(&mut module, &values.iter().copied().collect());
    if !has_capability(&module, CAPABILITY_INT64) && prune_functions(&mut module, &constants) {
        drop_debug_of_removed_ids(&mut module);
    }
    Some(module.words())
}

/// Ids index tables here; blinn's largest shader has about 30,000.
const MAX_BOUND: u32 = 1 << 22;
const OP_CAPABILITY: u16 = 17;
const CAPABILITY_INT64: u32 = 11;

fn has_capability(module: &Module, capability: u32) -> bool {
    module.instructions.iter().any(|&i| i.opcode == OP_CAPABILITY && module.operand(i, 0) == capability)
}

/// What is known of each id, in tables indexed by id.
struct Constants {
    bools: Vec<Option<bool>>,
    /// 32-bit integers, as their bits.
    ints: Vec<Option<u32>>,
}

impl Constants {
    fn bool(&self, id: u32) -> Option<bool> {
        self.bools.get(id as usize).copied().flatten()
    }

    fn int(&self, id: u32) -> Option<u32> {
        self.ints.get(id as usize).copied().flatten()
    }
}

/// Step 1: spec constants become constants; folded spec-constant operations too.
fn freeze(module: &mut Module, given: &HashMap<u32, u32>) -> Constants {
    #[derive(Clone, Copy, PartialEq)]
    enum Kind {
        Other,
        Bool,
        Int32,
        Float32,
    }
    let bound = module.bound() as usize;
    let mut kinds = vec![Kind::Other; bound];
    let mut spec_ids: Vec<Option<u32>> = vec![None; bound];
    for &i in &module.instructions {
        let (a, b) = (module.operand(i, 0) as usize, module.operand(i, 1));
        match i.opcode {
            op::DECORATE if b == DECORATION_SPEC_ID && a < bound => spec_ids[a] = Some(module.operand(i, 2)),
            op::TYPE_BOOL if a < bound => kinds[a] = Kind::Bool,
            op::TYPE_INT if b == 32 && a < bound => kinds[a] = Kind::Int32,
            op::TYPE_FLOAT if b == 32 && a < bound => kinds[a] = Kind::Float32,
            _ => {}
        }
    }
    let kind = |ty: u32| kinds.get(ty as usize).copied().unwrap_or(Kind::Other);
    let value_of = |id: u32| spec_ids.get(id as usize).copied().flatten().and_then(|spec| given.get(&spec)).copied();
    let mut constants = Constants { bools: vec![None; bound], ints: vec![None; bound] };
    let mut frozen = vec![false; bound];
    for k in 0..module.instructions.len() {
        let i = module.instructions[k];
        let (ty, id) = (module.operand(i, 0), module.operand(i, 1));
        if id as usize >= bound {
            continue;
        }
        let rewritten = match i.opcode {
            op::CONSTANT_TRUE | op::CONSTANT_FALSE => {
                constants.bools[id as usize] = Some(i.opcode == op::CONSTANT_TRUE);
                None
            }
            op::CONSTANT if kind(ty) == Kind::Int32 => {
                constants.ints[id as usize] = Some(module.operand(i, 2));
                None
            }
            op::SPEC_CONSTANT_TRUE | op::SPEC_CONSTANT_FALSE => {
                let value = value_of(id).map_or(i.opcode == op::SPEC_CONSTANT_TRUE, |v| v != 0);
                frozen[id as usize] = true;
                Some(Value::Bool(value))
            }
            op::SPEC_CONSTANT if module.operands(i).len() == 3 && matches!(kind(ty), Kind::Int32 | Kind::Float32) => {
                frozen[id as usize] = true;
                let value = value_of(id).unwrap_or(module.operand(i, 2));
                if kind(ty) == Kind::Float32 {
                    module.instructions[k] = module.make(op::CONSTANT, &[ty, id, value]);
                    None
                } else {
                    Some(Value::Int(value))
                }
            }
            op::SPEC_CONSTANT_OP => {
                match fold(module.operand(i, 2), &module.operands(i)[3.min(module.operands(i).len())..], &constants) {
                    Some(Value::Bool(b)) if kind(ty) == Kind::Bool => Some(Value::Bool(b)),
                    Some(Value::Int(n)) if kind(ty) == Kind::Int32 => Some(Value::Int(n)),
                    _ => None,
                }
            }
            _ => None,
        };
        match rewritten {
            Some(Value::Bool(b)) => {
                let opcode = if b { op::CONSTANT_TRUE } else { op::CONSTANT_FALSE };
                module.instructions[k] = module.make(opcode, &[ty, id]);
                constants.bools[id as usize] = Some(b);
            }
            Some(Value::Int(n)) => {
                module.instructions[k] = module.make(op::CONSTANT, &[ty, id, n]);
                constants.ints[id as usize] = Some(n);
            }
            None => {}
        }
    }
    let is_frozen_spec_id = |m: &Module, i: Instruction| {
        i.opcode == op::DECORATE
            && m.operand(i, 1) == DECORATION_SPEC_ID
            && frozen.get(m.operand(i, 0) as usize).copied().unwrap_or(false)
    };
    let kept: Vec<Instruction> =
        module.instructions.iter().copied().filter(|&i| !is_frozen_spec_id(module, i)).collect();
    module.instructions = kept;
    constants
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
    let b = |k: usize| operands.get(k).and_then(|&id| constants.bool(id));
    let n = |k: usize| operands.get(k).and_then(|&id| constants.int(id));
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

/// One block: the range of its instructions in the function, OpLabel first and the
/// terminator last, and its label.
struct Block {
    label: u32,
    first: usize,
    end: usize,
}

/// The blocks the terminator `t` can branch to (a 32-bit OpSwitch's literals are one word).
fn successors(module: &Module, t: Instruction) -> Vec<u32> {
    let o = module.operands(t);
    match t.opcode {
        op::BRANCH => o[..1.min(o.len())].to_vec(),
        op::BRANCH_CONDITIONAL if o.len() >= 3 => vec![o[1], o[2]],
        op::SWITCH if o.len() >= 2 => std::iter::once(o[1]).chain(o.iter().skip(3).step_by(2).copied()).collect(),
        _ => Vec::new(),
    }
}

/// Steps 2 and 3 for every function; whether any changed.
fn prune_functions(module: &mut Module, constants: &Constants) -> bool {
    let instructions = std::mem::take(&mut module.instructions);
    let mut out = Vec::with_capacity(instructions.len());
    let mut changed = false;
    let mut at = 0;
    while at < instructions.len() {
        if instructions[at].opcode != op::FUNCTION {
            out.push(instructions[at]);
            at += 1;
            continue;
        }
        let Some(length) = instructions[at..].iter().position(|i| i.opcode == op::FUNCTION_END) else {
            out.extend_from_slice(&instructions[at..]);
            break;
        };
        let function = &instructions[at..=at + length];
        match prune_function(module, function, constants) {
            Some(pruned) => {
                out.extend(pruned);
                changed = true;
            }
            None => out.extend_from_slice(function),
        }
        at += length + 1;
    }
    module.instructions = out;
    changed
}

/// The function (OpFunction to OpFunctionEnd) with its decided branches taken out, or None
/// where nothing changed or it holds a case this does not handle.
fn prune_function(module: &mut Module, function: &[Instruction], constants: &Constants) -> Option<Vec<Instruction>> {
    let blocks = blocks_of(module, function)?;
    let mut body: Vec<Instruction> = function.to_vec();
    let bound = module.bound() as usize;
    // The first predecessor of each label, and whether it has others.
    let mut predecessors: Vec<(u32, bool)> = vec![(0, false); bound];
    for b in &blocks {
        for s in successors(module, body[b.end - 1]) {
            let entry = predecessors.get_mut(s as usize)?;
            match *entry {
                (0, _) => *entry = (b.label, false),
                (first, _) if first != b.label => entry.1 = true,
                _ => {}
            }
        }
    }
    // Whether each instruction of the body is a merge instruction that goes.
    let mut merge_removed = vec![false; body.len()];
    for b in &blocks {
        if let Some(drop_merge) = decide_branch(module, &mut body, b, constants, &predecessors) {
            merge_removed[b.end - 2] = drop_merge;
        }
    }
    if body.as_slice() == function {
        return None;
    }
    let mut block_of = vec![usize::MAX; bound];
    for (n, b) in blocks.iter().enumerate() {
        block_of[b.label as usize] = n;
    }
    let block_successors: Vec<Vec<u32>> = blocks.iter().map(|b| successors(module, body[b.end - 1])).collect();
    let reachable = reachable_from_entry(&block_of, &block_successors)?;
    // Merge blocks that reachable headers name stay, as OpUnreachable; a continue target
    // that became unreachable would need its back edge rebuilt: not handled.
    let mut kept_as_unreachable = vec![false; blocks.len()];
    for b in blocks.iter().enumerate().filter(|(n, _)| reachable[*n]).map(|(_, b)| b) {
        let merge = body[b.end - 2];
        let named = match merge.opcode {
            op::SELECTION_MERGE if !merge_removed[b.end - 2] => [module.operand(merge, 0), 0],
            op::LOOP_MERGE => [module.operand(merge, 0), module.operand(merge, 1)],
            _ => continue,
        };
        for (role, &label) in named.iter().enumerate().filter(|(_, &l)| l != 0) {
            let target = *block_of.get(label as usize)?;
            if target == usize::MAX {
                return None;
            }
            if !reachable[target] {
                if role == 1 {
                    return None;
                }
                kept_as_unreachable[target] = true;
            }
        }
    }
    let from_live_edge = |parent: u32, label: u32| {
        let n = block_of.get(parent as usize).copied().unwrap_or(usize::MAX);
        n != usize::MAX && reachable[n] && block_successors[n].contains(&label)
    };
    let mut out: Vec<Instruction> = body[..blocks[0].first].to_vec();
    for (n, b) in blocks.iter().enumerate() {
        if reachable[n] {
            for (k, &i) in body.iter().enumerate().take(b.end).skip(b.first) {
                if merge_removed[k] {
                    continue;
                }
                if i.opcode != op::PHI {
                    out.push(i);
                    continue;
                }
                let operands = module.operands(i);
                let mut kept = operands[..2.min(operands.len())].to_vec();
                for pair in operands.get(2..).unwrap_or(&[]).chunks_exact(2) {
                    if from_live_edge(pair[1], b.label) {
                        kept.extend_from_slice(pair);
                    }
                }
                out.push(module.make(op::PHI, &kept));
            }
        } else if kept_as_unreachable[n] {
            out.push(body[b.first]);
            out.push(module.make(op::UNREACHABLE, &[]));
        }
    }
    out.push(*body.last()?);
    Some(out)
}

/// The function's blocks; None where one is shorter than a label and a terminator, or its
/// label is out of the module's bound.
fn blocks_of(module: &Module, function: &[Instruction]) -> Option<Vec<Block>> {
    let mut blocks: Vec<Block> = Vec::new();
    for (k, i) in function.iter().enumerate() {
        if i.opcode == op::LABEL {
            if let Some(last) = blocks.last_mut() {
                last.end = k;
            }
            blocks.push(Block { label: module.operand(*i, 0), first: k, end: function.len() - 1 });
        }
    }
    let malformed = blocks.is_empty() || blocks.iter().any(|b| b.end - b.first < 2 || b.label >= module.bound());
    (!malformed).then_some(blocks)
}

/// Which blocks the entry block (the first) reaches; None where a branch names a label that
/// is no block of the function.
fn reachable_from_entry(block_of: &[usize], block_successors: &[Vec<u32>]) -> Option<Vec<bool>> {
    let mut reachable = vec![false; block_successors.len()];
    reachable[0] = true;
    let mut stack = vec![0usize];
    while let Some(n) = stack.pop() {
        for &s in &block_successors[n] {
            let target = *block_of.get(s as usize).filter(|&&t| t != usize::MAX)?;
            if !reachable[target] {
                reachable[target] = true;
                stack.push(target);
            }
        }
    }
    Some(reachable)
}

/// Step 2 for one block: its terminator rewritten in `body` where its condition is known.
/// None where nothing changed; else whether its merge instruction (just before) goes.
fn decide_branch(
    module: &mut Module,
    body: &mut [Instruction],
    block: &Block,
    constants: &Constants,
    predecessors: &[(u32, bool)],
) -> Option<bool> {
    let t = body[block.end - 1];
    let merge = body[block.end - 2];
    let merge_label = match merge.opcode {
        op::LOOP_MERGE => return None,
        op::SELECTION_MERGE => Some(module.operand(merge, 0)),
        _ => None,
    };
    let o = module.operands(t).to_vec();
    let (terminator, drop_merge) = match t.opcode {
        op::BRANCH_CONDITIONAL if o.len() >= 3 => {
            let value = constants.bool(o[0])?;
            let (taken, dead) = if value { (o[1], o[2]) } else { (o[2], o[1]) };
            if taken == dead {
                return None;
            }
            // Without its other way the selection is no construct: the taken way becomes an
            // unconditional branch inside the enclosing one. A selection's own blocks leave it
            // only through its merge, so nothing else named the merge as this header's.
            (module.make(op::BRANCH, &[taken]), merge_label.is_some())
        }
        op::SWITCH => {
            let m = merge_label?;
            let value = constants.int(*o.first()?)?;
            if o.len() < 4 || o.len() % 2 != 0 {
                return None;
            }
            let default = o[1];
            let cases: Vec<(u32, u32)> = o[2..].chunks_exact(2).map(|c| (c[0], c[1])).collect();
            let taken = cases.iter().find(|(literal, _)| *literal == value).map_or(default, |&(_, target)| target);
            // One default, the taken target: no edge that was not there before (the merge's
            // OpPhi would need a pair for it). A case reached from anywhere but this switch
            // (a fall-through) must stay a case, so such a switch stays as it is.
            let reached_elsewhere = |target: u32| {
                let (first, others) = predecessors.get(target as usize).copied().unwrap_or((0, true));
                others || first != block.label
            };
            let mut dropped = std::iter::once(default).chain(cases.iter().map(|&(_, target)| target));
            if dropped.any(|d| d != taken && d != m && reached_elsewhere(d)) {
                return None;
            }
            (module.make(op::SWITCH, &[o[0], taken]), false)
        }
        _ => return None,
    };
    body[block.end - 1] = terminator;
    Some(drop_merge)
}

/// Names and decorations whose target no remaining instruction defines.
fn drop_debug_of_removed_ids(module: &mut Module) {
    const TARGETING: [u16; 6] =
        [op::NAME, op::MEMBER_NAME, op::DECORATE, op::MEMBER_DECORATE, op::DECORATE_ID, op::DECORATE_STRING];
    // Every id in the first two operands of the other instructions: each result id is among
    // them (after a result type or without one), so nothing still defined loses its name or
    // decoration; a removed id appears in none of them, since nothing that remains uses it.
    let mut mentioned = vec![false; module.bound() as usize];
    for &i in module.instructions.iter().filter(|i| !TARGETING.contains(&i.opcode)) {
        for &id in module.operands(i).iter().take(2) {
            if let Some(m) = mentioned.get_mut(id as usize) {
                *m = true;
            }
        }
    }
    let keep = |m: &Module, i: Instruction| {
        !TARGETING.contains(&i.opcode) || mentioned.get(m.operand(i, 0) as usize).copied().unwrap_or(true)
    };
    let kept: Vec<Instruction> = module.instructions.iter().copied().filter(|&i| keep(module, i)).collect();
    module.instructions = kept;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Constants: ids 1 and 2 are false and true, 3.. hold 0, 7, -3 (as bits) and 32.
    fn constants() -> Constants {
        let mut c = Constants { bools: vec![None; 8], ints: vec![None; 8] };
        c.bools[1] = Some(false);
        c.bools[2] = Some(true);
        for (id, v) in [(3, 0), (4, 7), (5, (-3i32) as u32), (6, 32)] {
            c.ints[id] = Some(v);
        }
        c
    }

    #[test]
    fn folding_follows_spirv_on_known_operands() {
        let c = constants();
        // IAdd, SDiv of -3 by 7, UDiv, ShiftLeftLogical by 7
        assert_eq!(fold(128, &[4, 5], &c), Some(Value::Int(4)));
        assert_eq!(fold(135, &[5, 4], &c), Some(Value::Int(0)));
        assert_eq!(fold(134, &[5, 4], &c), Some(Value::Int(((-3i32) as u32) / 7)));
        assert_eq!(fold(196, &[4, 4], &c), Some(Value::Int(7 << 7)));
        // SLessThan and ULessThan differ on -3 < 7.
        assert_eq!(fold(177, &[5, 4], &c), Some(Value::Bool(true)));
        assert_eq!(fold(176, &[5, 4], &c), Some(Value::Bool(false)));
        // LogicalNot, LogicalAnd, Select of integers and of booleans
        assert_eq!(fold(168, &[1], &c), Some(Value::Bool(true)));
        assert_eq!(fold(167, &[1, 2], &c), Some(Value::Bool(false)));
        assert_eq!(fold(169, &[2, 4, 3], &c), Some(Value::Int(7)));
        assert_eq!(fold(169, &[1, 2, 1], &c), Some(Value::Bool(false)));
    }

    #[test]
    fn undefined_or_unknown_operations_are_not_folded() {
        let c = constants();
        assert_eq!(fold(134, &[4, 3], &c), None, "division by zero");
        assert_eq!(fold(137, &[4, 3], &c), None, "remainder by zero");
        assert_eq!(fold(196, &[4, 6], &c), None, "a shift by 32");
        assert_eq!(fold(128, &[4, 7], &c), None, "an operand that is not a known constant");
        assert_eq!(fold(128, &[4], &c), None, "an operand missing");
        assert_eq!(fold(129, &[4, 4], &c), None, "FAdd is not folded");
    }
}
