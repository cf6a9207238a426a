//! Ipopt's `ApplicationReturnStatus` as a Rust enum.

use std::fmt;

/// Outcome of an Ipopt solve (`ApplicationReturnStatus`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IpoptStatus {
    /// `Solve_Succeeded` (0).
    SolveSucceeded,
    /// `Solved_To_Acceptable_Level` (1).
    SolvedToAcceptableLevel,
    /// `Infeasible_Problem_Detected` (2).
    InfeasibleProblemDetected,
    /// `Search_Direction_Becomes_Too_Small` (3).
    SearchDirectionBecomesTooSmall,
    /// `Diverging_Iterates` (4).
    DivergingIterates,
    /// `User_Requested_Stop` (5): the progress callback returned `false`
    /// or a callback failed.
    UserRequestedStop,
    /// `Feasible_Point_Found` (6).
    FeasiblePointFound,
    /// `Maximum_Iterations_Exceeded` (-1).
    MaximumIterationsExceeded,
    /// `Restoration_Failed` (-2).
    RestorationFailed,
    /// `Error_In_Step_Computation` (-3).
    ErrorInStepComputation,
    /// `Maximum_CpuTime_Exceeded` (-4).
    MaximumCpuTimeExceeded,
    /// `Maximum_WallTime_Exceeded` (-5, Ipopt >= 3.14 only).
    MaximumWallTimeExceeded,
    /// `Not_Enough_Degrees_Of_Freedom` (-10).
    NotEnoughDegreesOfFreedom,
    /// `Invalid_Problem_Definition` (-11).
    InvalidProblemDefinition,
    /// `Invalid_Option` (-12).
    InvalidOption,
    /// `Invalid_Number_Detected` (-13).
    InvalidNumberDetected,
    /// `Unrecoverable_Exception` (-100).
    UnrecoverableException,
    /// `NonIpopt_Exception_Thrown` (-101).
    NonIpoptExceptionThrown,
    /// `Insufficient_Memory` (-102).
    InsufficientMemory,
    /// `Internal_Error` (-199).
    InternalError,
    /// A code this binding does not know.
    Unknown(i32),
}

impl IpoptStatus {
    /// Maps Ipopt's C return code.
    pub fn from_code(code: i32) -> Self {
        use IpoptStatus::*;
        match code {
            0 => SolveSucceeded,
            1 => SolvedToAcceptableLevel,
            2 => InfeasibleProblemDetected,
            3 => SearchDirectionBecomesTooSmall,
            4 => DivergingIterates,
            5 => UserRequestedStop,
            6 => FeasiblePointFound,
            -1 => MaximumIterationsExceeded,
            -2 => RestorationFailed,
            -3 => ErrorInStepComputation,
            -4 => MaximumCpuTimeExceeded,
            -5 => MaximumWallTimeExceeded,
            -10 => NotEnoughDegreesOfFreedom,
            -11 => InvalidProblemDefinition,
            -12 => InvalidOption,
            -13 => InvalidNumberDetected,
            -100 => UnrecoverableException,
            -101 => NonIpoptExceptionThrown,
            -102 => InsufficientMemory,
            -199 => InternalError,
            c => Unknown(c),
        }
    }

    /// Ipopt's C return code.
    pub fn code(self) -> i32 {
        use IpoptStatus::*;
        match self {
            SolveSucceeded => 0,
            SolvedToAcceptableLevel => 1,
            InfeasibleProblemDetected => 2,
            SearchDirectionBecomesTooSmall => 3,
            DivergingIterates => 4,
            UserRequestedStop => 5,
            FeasiblePointFound => 6,
            MaximumIterationsExceeded => -1,
            RestorationFailed => -2,
            ErrorInStepComputation => -3,
            MaximumCpuTimeExceeded => -4,
            MaximumWallTimeExceeded => -5,
            NotEnoughDegreesOfFreedom => -10,
            InvalidProblemDefinition => -11,
            InvalidOption => -12,
            InvalidNumberDetected => -13,
            UnrecoverableException => -100,
            NonIpoptExceptionThrown => -101,
            InsufficientMemory => -102,
            InternalError => -199,
            Unknown(c) => c,
        }
    }

    /// True when Ipopt returned a locally optimal (or, for
    /// `Solved_To_Acceptable_Level`, acceptable; for `Feasible_Point_Found`,
    /// feasible square-problem) point.
    pub fn is_success(self) -> bool {
        matches!(
            self,
            Self::SolveSucceeded | Self::SolvedToAcceptableLevel | Self::FeasiblePointFound
        )
    }
}

impl fmt::Display for IpoptStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{self:?} ({})", self.code())
    }
}
