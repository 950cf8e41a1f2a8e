//! Sizes derived from the joint count `N` that stable Rust cannot write as `5 * N` or `N + 1`.
//!
//! A type generic over `N` that also needs the plant state length `S = 5 N` (`(q, q', P1, P2,
//! xv)`) or the parameter count `P = N + 1` (`theta = [mL, Tn_1..Tn_N]`, (9)-(10)) takes them as
//! const parameters of their own, bound by `Joints<N>: StateSize<S>` or `Joints<N>:
//! ParamSize<P>`. The traits are implemented only for the true pairs (`N = 1..=MAX_JOINTS`),
//! so a wrong pair does not compile, and the compiler infers `S` and `P` from `N` where a
//! type is written with `_`.

use crate::MAX_JOINTS;

/// The joint count `N` as a type, to carry the [`StateSize`] and [`ParamSize`] bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Joints<const N: usize>;

/// `S` is the plant state length `5 N` of an arm of `N` joints.
pub trait StateSize<const S: usize> {}

/// `P` is the parameter count `N + 1` of an arm of `N` joints: `theta = [mL, Tn_1..Tn_N]`.
pub trait ParamSize<const P: usize>: EstimateSize<P> {}

/// `A` is a length of the estimator's vector for an arm of `N` joints: `theta` itself
/// (`N + 1`), or `theta` followed by one rod friction coefficient per joint (`2 N + 1`,
/// viscous) or two (`3 N + 1`, viscous then Coulomb; [`crate::control::friction`]).
pub trait EstimateSize<const A: usize> {}

macro_rules! joint_sizes {
    ($($n:literal => $s:literal, $p:literal, $v:literal, $c:literal;)*) => {
        $(
            impl StateSize<$s> for Joints<$n> {}
            impl ParamSize<$p> for Joints<$n> {}
            impl EstimateSize<$p> for Joints<$n> {}
            impl EstimateSize<$v> for Joints<$n> {}
            impl EstimateSize<$c> for Joints<$n> {}
        )*
        /// The joint counts with sizes defined, `1..=MAX_JOINTS`.
        pub const SIZED_JOINT_COUNTS: &[usize] = &[$($n),*];
    };
}

joint_sizes! {
    1 => 5, 2, 3, 4;
    2 => 10, 3, 5, 7;
    3 => 15, 4, 7, 10;
    4 => 20, 5, 9, 13;
    5 => 25, 6, 11, 16;
    6 => 30, 7, 13, 19;
}

/// The plant state length `5 N` (for run-time checks and messages).
pub const fn state_size(joints: usize) -> usize {
    5 * joints
}

/// The parameter count `N + 1` (for run-time checks and messages).
pub const fn param_size(joints: usize) -> usize {
    joints + 1
}

/// The number of rod friction coefficients per joint in an estimate of `len` entries for an
/// arm of `joints` joints: 0 (`theta` alone), 1 (viscous) or 2 (viscous and Coulomb).
pub const fn friction_terms(joints: usize, len: usize) -> usize {
    (len - 1 - joints) / joints
}

/// The largest estimate length: `3 MAX_JOINTS + 1`.
pub const MAX_ESTIMATE_LEN: usize = 3 * MAX_JOINTS + 1;

const _: () = assert!(SIZED_JOINT_COUNTS.len() == MAX_JOINTS);

#[cfg(test)]
mod tests {
    use super::*;

    fn state_len<const N: usize, const S: usize>() -> usize
    where
        Joints<N>: StateSize<S>,
    {
        S
    }

    fn param_len<const N: usize, const P: usize>() -> usize
    where
        Joints<N>: ParamSize<P>,
    {
        P
    }

    #[test]
    fn sizes_are_inferred_from_the_joint_count() {
        assert_eq!(state_len::<1, _>(), state_size(1));
        assert_eq!(state_len::<4, _>(), state_size(4));
        assert_eq!(state_len::<6, _>(), state_size(6));
        assert_eq!(param_len::<2, _>(), param_size(2));
        assert_eq!(param_len::<3, _>(), param_size(3));
        assert_eq!(param_len::<5, _>(), param_size(5));
        for (i, n) in SIZED_JOINT_COUNTS.iter().enumerate() {
            assert_eq!(*n, i + 1);
        }
    }

    fn estimate_len<const N: usize, const A: usize>() -> usize
    where
        Joints<N>: EstimateSize<A>,
    {
        A
    }

    #[test]
    fn friction_terms_count_the_coefficients_per_joint() {
        assert_eq!(friction_terms(3, estimate_len::<3, 4>()), 0);
        assert_eq!(friction_terms(3, estimate_len::<3, 7>()), 1);
        assert_eq!(friction_terms(3, estimate_len::<3, 10>()), 2);
        assert_eq!(friction_terms(1, estimate_len::<1, 4>()), 2);
        assert_eq!(friction_terms(6, estimate_len::<6, 19>()), 2);
        assert_eq!(MAX_ESTIMATE_LEN, 19);
    }
}
