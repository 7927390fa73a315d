//! Why the optimizer rewrote something: one [`Reason`] per rule or pass
//! step (LLVM's `STATISTIC`, Cranelift's named rules), counted in a
//! [`super::Counts`] and printed by `salt compile --explain`. The IR file
//! tests name the reasons each case must produce (`; rewrites:`), and a
//! test checks that every reason is named by one of them.

macro_rules! reasons {
    ($($(#[$doc:meta])* $name:ident => $text:literal,)*) => {
        /// A rewrite's reason; its [`Reason::text`] is what reports print.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub enum Reason {
            $($(#[$doc])* $name,)*
        }

        impl Reason {
            /// Every reason, in declaration order.
            pub const ALL: &'static [Reason] = &[$(Reason::$name,)*];

            /// The reason as reports and the IR file tests spell it.
            pub fn text(self) -> &'static str {
                match self {
                    $(Reason::$name => $text,)*
                }
            }
        }
    };
}

reasons! {
    // The simplify pass.
    /// An operation of constants, computed (kept where its f64 value
    /// rounds to its f32 one).
    ConstantFolded => "constant folded",
    /// A load whose value the pass knows (after a store, or a load).
    KnownLoad => "load of a known value",
    /// Value numbering across source positions (-O2).
    EqualExpression => "equal to an earlier expression",
    StoreOfHeldValue => "store of the value the local holds",
    ConstantIf => "if on a constant condition",
    EmptyIf => "if with empty arms",
    LoopInvariantHoisted => "loop-invariant expression hoisted",
    LoopUnrolled => "loop of a constant trip count unrolled",
    // The dead code pass.
    UnusedExpression => "unused expression",
    UnreadStore => "store to a local nothing reads",
    OverwrittenStore => "store overwritten before a load",
    IfWithoutEffect => "if without an effect",
    UncalledHelper => "helper nothing calls",
    // Exact algebra (`rules`): booleans and selects.
    AndOrTrueFalse => "and with true / or with false",
    AndOrFalseTrue => "and with false / or with true",
    AndOrSelf => "and/or of a value with itself",
    SelectOfEqualValues => "select of equal values",
    SelectOnConstant => "select on a constant",
    SelectOnNegatedCondition => "select on a negated condition",
    SelectOfNegationByBit => "select of a value and its negation by a bit",
    TwoEqualitiesOneBitApart => "two equalities one bit apart",
    // Floats (identities that hold for every value, -0 and NaN included).
    FloatMultiplyByOne => "float multiply by one",
    FloatDivideByOne => "float divide by one",
    FloatDivideByPowerOfTwo => "float divide by a power of two",
    FloatAddOfNegativeZero => "float add of -0",
    FloatSubtractOfPositiveZero => "float subtract of +0",
    DoubleNegation => "double negation",
    MinMaxSelf => "min/max of a value with itself",
    SignFlipByConstant => "sign flip by a constant",
    // Triples.
    ComponentOfComposed => "component of a composed value",
    ComponentOfSplat => "component of a splat",
    SplatOperation => "component-wise operation of splats",
    // Integers (wrapping i32).
    AndAllOnes => "and with all ones",
    AndZero => "and with zero",
    AndSelf => "and of a value with itself",
    MaskOfMasked => "mask of a masked value",
    BitTestOfShifted => "bit test of a shifted value",
    XorZero => "xor with zero",
    XorSelf => "xor of a value with itself",
    ShiftByZero => "shift by zero",
    IntegerAddZero => "integer add of zero",
    IntegerSubtractZero => "integer subtract of zero",
    IntegerSubtractSelf => "integer subtract of a value from itself",
    IntegerMultiplyByOne => "integer multiply by one",
    IntegerMultiplyByZero => "integer multiply by zero",
    IntegerDivideByOne => "integer divide by one",
    IntegerComparisonSelf => "integer comparison of a value with itself",
    // Tables.
    TableIndexWraps => "table index wraps itself",
}

impl Reason {
    /// The reason spelled `text` (as the IR file tests name them).
    pub fn from_text(text: &str) -> Option<Reason> {
        Reason::ALL.iter().copied().find(|r| r.text() == text)
    }
}

impl std::fmt::Display for Reason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.text())
    }
}

#[cfg(test)]
mod tests {
    use super::Reason;

    #[test]
    fn texts_are_distinct_and_found_again() {
        for r in Reason::ALL {
            assert_eq!(Reason::from_text(r.text()), Some(*r));
        }
        let texts: std::collections::HashSet<_> = Reason::ALL.iter().map(|r| r.text()).collect();
        assert_eq!(texts.len(), Reason::ALL.len());
    }
}
