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

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Instruction {
    pub opcode: u16,
    /// The operands: every word after the first.
    pub operands: Vec<u32>,
}

impl Instruction {
    pub fn new(opcode: u16, operands: Vec<u32>) -> Instruction {
        Instruction { opcode, operands }
    }

    /// Operand `i`, or 0 where the instruction is shorter (0 is never a valid id).
    pub fn operand(&self, i: usize) -> u32 {
        self.operands.get(i).copied().unwrap_or(0)
    }
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Module {
    pub header: [u32; 5],
    pub instructions: Vec<Instruction>,
}

impl Module {
    /// None where the words are not a well-formed module: a wrong magic number, a header cut
    /// short, or an instruction whose word count is 0 or runs past the end.
    pub fn parse(words: &[u32]) -> Option<Module> {
        let header: [u32; 5] = words.get(..5)?.try_into().ok()?;
        if header[0] != MAGIC {
            return None;
        }
        let mut instructions = Vec::new();
        let mut at = 5;
        while at < words.len() {
            let count = (words[at] >> 16) as usize;
            if count == 0 || at + count > words.len() {
                return None;
            }
            instructions.push(Instruction::new((words[at] & 0xffff) as u16, words[at + 1..at + count].to_vec()));
            at += count;
        }
        Some(Module { header, instructions })
    }

    pub fn words(&self) -> Vec<u32> {
        let mut words = self.header.to_vec();
        for i in &self.instructions {
            words.push(((i.operands.len() as u32 + 1) << 16) | u32::from(i.opcode));
            words.extend_from_slice(&i.operands);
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
        let module = Module::parse(&words).unwrap();
        assert_eq!(module.instructions.len(), 2);
        assert_eq!(module.instructions[1], Instruction::new(14, vec![0, 1]));
        assert_eq!(module.words(), words);
    }

    #[test]
    fn malformed_words_are_refused() {
        assert!(Module::parse(&[MAGIC, 0, 0, 1]).is_none(), "header cut short");
        assert!(Module::parse(&[1, 0, 0, 1, 0]).is_none(), "wrong magic");
        assert!(Module::parse(&[MAGIC, 0, 0, 1, 0, 0]).is_none(), "word count 0");
        assert!(Module::parse(&[MAGIC, 0, 0, 1, 0, (3 << 16) | 17, 1]).is_none(), "runs past the end");
    }
}
