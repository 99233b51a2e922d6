//! A SPIR-V module as a list of instructions, for rewriting (gpu::specialize): the header's
//! five words, then each instruction's words, its first word (word count << 16 | opcode)
//! included. Only what the rewrite needs is named here; the SPIR-V specification's
//! "Physical Layout" and "Instructions" sections define it all.

/// The first word of every module.
pub const MAGIC: u32 = 0x0723_0203;

pub mod op {
    pub const NAME: u16 = 5;
    pub const MEMBER_NAME: u16 = 6;
    pub const DECORATE: u16 = 71;
    pub const MEMBER_DECORATE: u16 = 72;
    pub const DECORATE_ID: u16 = 332;
    pub const DECORATE_STRING: u16 = 5632;
    pub const TYPE_BOOL: u16 = 20;
    pub const TYPE_INT: u16 = 21;
    pub const TYPE_FLOAT: u16 = 22;
    pub const CONSTANT_TRUE: u16 = 41;
    pub const CONSTANT_FALSE: u16 = 42;
    pub const CONSTANT: u16 = 43;
    pub const SPEC_CONSTANT_TRUE: u16 = 48;
    pub const SPEC_CONSTANT_FALSE: u16 = 49;
    pub const SPEC_CONSTANT: u16 = 50;
    pub const SPEC_CONSTANT_OP: u16 = 52;
    pub const FUNCTION: u16 = 54;
    pub const FUNCTION_END: u16 = 56;
    pub const PHI: u16 = 245;
    pub const LOOP_MERGE: u16 = 246;
    pub const SELECTION_MERGE: u16 = 247;
    pub const LABEL: u16 = 248;
    pub const BRANCH: u16 = 249;
    pub const BRANCH_CONDITIONAL: u16 = 250;
    pub const SWITCH: u16 = 251;
    pub const UNREACHABLE: u16 = 255;
}

/// The SpecId decoration.
pub const DECORATION_SPEC_ID: u32 = 1;

/// One instruction: its opcode and where its operands (every word after the first) lie in
/// the module's storage. A handle, cheap to copy: rewriting an instruction stores the new
/// operands and replaces the handle, so no instruction owns an allocation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Instruction {
    pub opcode: u16,
    start: u32,
    count: u32,
}

#[derive(Clone, Debug)]
pub struct Module {
    pub header: [u32; 5],
    /// The instructions in order.
    pub instructions: Vec<Instruction>,
    /// Operand words: the parsed module's, then those of instructions made since.
    storage: Vec<u32>,
}

impl Module {
    /// None where the words are not a well-formed module: a wrong magic number, a header cut
    /// short, or an instruction whose word count is 0 or runs past the end.
    pub fn parse(words: &[u32]) -> Option<Module> {
        let header: [u32; 5] = words.get(..5)?.try_into().ok()?;
        if header[0] != MAGIC {
            return None;
        }
        let mut instructions = Vec::with_capacity(words.len() / 4);
        let mut at = 5;
        while at < words.len() {
            let count = (words[at] >> 16) as usize;
            if count == 0 || at + count > words.len() {
                return None;
            }
            let opcode = (words[at] & 0xffff) as u16;
            instructions.push(Instruction { opcode, start: at as u32 + 1, count: count as u32 - 1 });
            at += count;
        }
        Some(Module { header, instructions, storage: words.to_vec() })
    }

    /// The ids the header says the module's ids are below.
    pub fn bound(&self) -> u32 {
        self.header[3]
    }

    pub fn operands(&self, i: Instruction) -> &[u32] {
        &self.storage[i.start as usize..(i.start + i.count) as usize]
    }

    /// Operand `k`, or 0 where the instruction is shorter (0 is never a valid id).
    pub fn operand(&self, i: Instruction, k: usize) -> u32 {
        self.operands(i).get(k).copied().unwrap_or(0)
    }

    /// A new instruction, not yet placed in `instructions`.
    pub fn make(&mut self, opcode: u16, operands: &[u32]) -> Instruction {
        let start = self.storage.len() as u32;
        self.storage.extend_from_slice(operands);
        Instruction { opcode, start, count: operands.len() as u32 }
    }

    pub fn words(&self) -> Vec<u32> {
        let mut words = Vec::with_capacity(5 + self.instructions.iter().map(|i| i.count as usize + 1).sum::<usize>());
        words.extend_from_slice(&self.header);
        for &i in &self.instructions {
            words.push(((i.count + 1) << 16) | u32::from(i.opcode));
            words.extend_from_slice(self.operands(i));
        }
        words
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsing_and_writing_give_the_same_words() {
        let words = [MAGIC, 0x0001_0500, 0, 10, 0, (2 << 16) | 17, 1, (3 << 16) | 14, 0, 1];
        let mut module = Module::parse(&words).unwrap();
        assert_eq!(module.instructions.len(), 2);
        let second = module.instructions[1];
        assert_eq!((second.opcode, module.operands(second)), (14, &[0, 1][..]));
        assert_eq!(module.words(), words);
        // A replaced instruction is written with its new operands and length.
        module.instructions[0] = module.make(17, &[2, 3]);
        let mut expected = words.to_vec();
        expected.splice(5..7, [(3 << 16) | 17, 2, 3]);
        assert_eq!(module.words(), expected);
    }

    #[test]
    fn malformed_words_are_refused() {
        assert!(Module::parse(&[MAGIC, 0, 0, 1]).is_none(), "header cut short");
        assert!(Module::parse(&[1, 0, 0, 1, 0]).is_none(), "wrong magic");
        assert!(Module::parse(&[MAGIC, 0, 0, 1, 0, 0]).is_none(), "word count 0");
        assert!(Module::parse(&[MAGIC, 0, 0, 1, 0, (3 << 16) | 17, 1]).is_none(), "runs past the end");
    }
}
