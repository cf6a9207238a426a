//! The parsed `motion!` specification: a small syntax tree that keeps every user token's span
//! so that `check` can point its errors at them.

pub mod clearance;

use proc_macro2::Span;

/// A source range from `.0` to `.1` (both ends' spans; stable Rust cannot join spans, but an
/// error built from two tokens underlines everything between them).
#[derive(Clone, Copy, Debug)]
pub struct Sp(pub Span, pub Span);

impl Sp {
    /// A range from `self`'s start to `other`'s end.
    pub fn to(self, other: Sp) -> Sp {
        Sp(self.0, other.1)
    }
    /// An error underlining the whole range.
    pub fn error(self, msg: impl std::fmt::Display) -> syn::Error {
        let tokens: proc_macro2::TokenStream = [
            proc_macro2::TokenTree::Ident(proc_macro2::Ident::new("a", self.0)),
            proc_macro2::TokenTree::Ident(proc_macro2::Ident::new("b", self.1)),
        ]
        .into_iter()
        .collect();
        syn::Error::new_spanned(tokens, msg)
    }
}

/// A name written by the user: an identifier (`l_sole`) or a string literal
/// (`"base_link-base_fixed_joint"`, for URDF names that are not Rust identifiers).
#[derive(Clone, Debug)]
pub struct Name {
    /// The name.
    pub value: String,
    /// Where it was written.
    pub span: Span,
}

/// A number: a literal (optionally negated), known at compile time, or a Rust expression in
/// braces (`{ 0.5 * L }`), evaluated at run time and not checked by the macro.
#[derive(Clone, Debug)]
pub enum Num {
    /// A literal value.
    Lit {
        /// The value.
        value: f64,
        /// Where it was written (the minus sign included).
        span: Sp,
    },
    /// A braced expression, cast to `f64`.
    Expr(Box<syn::Expr>),
}

impl Num {
    /// The value, when it is a literal.
    pub fn value(&self) -> Option<f64> {
        match self {
            Num::Lit { value, .. } => Some(*value),
            Num::Expr(_) => None,
        }
    }
    /// Where it was written.
    pub fn span(&self) -> Sp {
        match self {
            Num::Lit { span, .. } => *span,
            Num::Expr(e) => {
                let mut it = quote::ToTokens::to_token_stream(&**e).into_iter();
                let first = it.next().map_or_else(Span::call_site, |t| t.span());
                let last = it.last().map_or(first, |t| t.span());
                Sp(first, last)
            }
        }
    }
}

/// `lo..hi`, a closed interval; a missing end is unbounded (`lo..`, `..hi`, `..`).
#[derive(Clone, Debug)]
pub struct Range {
    /// Lower end (`None`: minus infinity).
    pub lo: Option<Num>,
    /// Upper end (`None`: plus infinity).
    pub hi: Option<Num>,
    /// The whole range.
    pub span: Sp,
}

/// `(x, y, z)`.
#[derive(Clone, Debug)]
pub struct Vec3 {
    /// The three numbers.
    pub items: [Num; 3],
    /// The parenthesised group.
    pub span: Span,
}

/// How the robot's root is attached.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Base {
    /// `with free_flyer` (the default).
    FreeFlyer,
    /// `with fixed_base`.
    Fixed,
}

/// `robot "path.urdf" with free_flyer;`
#[derive(Clone, Debug)]
pub struct Robot {
    /// Path relative to the calling crate's `Cargo.toml` directory (or absolute).
    pub path: syn::LitStr,
    /// Base attachment.
    pub base: Base,
}

/// `surface NAME at (x, y, z) [rpy (r, p, y)] friction MU [extent (lx, ly, lz)];`
#[derive(Clone, Debug)]
pub struct Surface {
    /// Name.
    pub name: Name,
    /// Origin in the world.
    pub xyz: Vec3,
    /// Orientation (ZYX Euler); zero when absent.
    pub rpy: Option<Vec3>,
    /// Friction coefficient.
    pub friction: Num,
    /// Display box extent.
    pub extent: Option<Vec3>,
}

/// Where a contact's points are in its robot frame.
#[derive(Clone, Debug)]
pub enum Points {
    /// `rectangle(lx, ly) [centred (x, y, z)]`: the four corners.
    Rectangle {
        /// Size along x.
        lx: Num,
        /// Size along y.
        ly: Num,
        /// Centre (origin when absent).
        centre: Option<Vec3>,
    },
    /// `[(x, y, z), ...]`.
    List(Vec<Vec3>, Span),
}

/// One clause of a contact's target pose.
#[derive(Clone, Debug)]
pub enum Target {
    /// `at (x, y, z)`: fixed position.
    At(Vec3),
    /// `rpy (r, p, y)`: fixed orientation.
    Rpy(Vec3),
    /// `x = v`: one fixed component (0..6 = x, y, z, roll, pitch, yaw).
    Fixed(usize, Span, Num),
    /// `x free` or `x free(lo..hi)`: one floating component.
    Free(usize, Span, Option<Range>),
}

/// `contact NAME: FRAME on SURFACE, points ..., clauses...;`
#[derive(Clone, Debug)]
pub struct Contact {
    /// Name.
    pub name: Name,
    /// Robot frame (link or joint).
    pub frame: Name,
    /// Surface.
    pub surface: Name,
    /// Contact points.
    pub points: Points,
    /// Target clauses, in order (later ones override earlier ones).
    pub targets: Vec<Target>,
    /// Friction override.
    pub friction: Option<Num>,
}

/// A phase duration.
#[derive(Clone, Debug)]
pub enum Duration {
    /// `0.8 s`.
    Fixed(Num),
    /// `0.5..2.0 s`: a decision variable.
    Free(Range),
}

/// The active contacts of a phase.
#[derive(Clone, Debug)]
pub enum PhaseContacts {
    /// `contacts [a, b]`.
    List(Vec<Name>, Span),
    /// `contacts unchanged`: the previous phase's contacts, kept on purpose.
    Unchanged(Span),
}

/// `phase NAME: DURATION s, [N intervals,] contacts ...;`
#[derive(Clone, Debug)]
pub struct Phase {
    /// Name.
    pub name: Name,
    /// Duration.
    pub duration: Duration,
    /// Number of B-spline intervals (`None`: chosen by mcmotion from the start motion).
    pub intervals: Option<(usize, Span)>,
    /// Active contacts.
    pub contacts: PhaseContacts,
}

/// A quantity that can be bounded or, for some, fixed at an instant.
#[derive(Clone, Debug)]
pub enum Quantity {
    /// `base_wrench.fz`: component 0..6 (mx, my, mz, fx, fy, fz).
    BaseWrench(usize),
    /// `com.z`: axis 0..3.
    Com(usize),
    /// `frame F.z`: position axis 0..3.
    FramePosition(Name, usize),
    /// `frame F.yaw`: Euler angle 0..3.
    FrameOrientation(Name, usize),
    /// `dof J`: one coordinate.
    Dof(Name),
}

/// `at start of P` / `at end of P`.
#[derive(Clone, Debug)]
pub struct Instant {
    /// End of the phase rather than its start.
    pub end: bool,
    /// Phase.
    pub phase: Name,
}

/// A `constraint ...;` item.
#[derive(Clone, Debug)]
pub enum Constraint {
    /// `Q in lo..hi [during [P, ...]]`, `Q >= v`, `Q <= v`.
    Bound {
        /// What is bounded.
        quantity: Quantity,
        /// Where the quantity was written.
        quantity_span: Sp,
        /// Bounds.
        range: Range,
        /// Phases (all when absent).
        during: Option<Vec<Name>>,
    },
    /// `rest at start of P`.
    Rest(Instant),
    /// `posture at end of P { dof: value, ... }`.
    Posture(Instant, Vec<(Name, Num)>),
    /// `frame F at end of P = (x, _, z)`, or `frame F.z at end of P = v`.
    FrameAt(Instant, Name, [Option<Num>; 3]),
    /// `dof J at end of P = v` (a one-dof posture).
    DofAt(Instant, Name, Num),
    /// `custom PATH in lo..hi [during [P, ...]]`: a function registered with
    /// `#[mcmotion::constraint]` (resolved where the macro is called).
    Custom {
        /// Path of the function (and of its registration type).
        path: syn::Path,
        /// Bounds.
        range: Range,
        /// Phases (all when absent).
        during: Option<Vec<Name>>,
    },
}

/// `cost { time: a, torque: b, jerk: c };` (absent keys keep the defaults).
#[derive(Clone, Debug, Default)]
pub struct Cost {
    /// Weight on the total duration.
    pub time: Option<Num>,
    /// Weight on squared torques.
    pub torque: Option<Num>,
    /// Weight on squared jerks.
    pub jerk: Option<Num>,
}

/// `enclosure: bernstein | extrema | grid(k)`.
#[derive(Clone, Debug)]
pub enum Enclosure {
    /// Bernstein coefficients.
    Bernstein,
    /// Exact extrema.
    Extrema,
    /// `grid(k)` samples.
    Grid(usize, Span),
}

/// `hessian: exact | single | limited_memory`.
#[derive(Clone, Copy, Debug)]
pub enum Hessian {
    /// The exact Hessian of the Lagrangian.
    Exact,
    /// The same, swept in single precision.
    Single,
    /// Ipopt's L-BFGS approximation.
    LimitedMemory,
}

/// `friction: cone | pyramid`.
#[derive(Clone, Copy, Debug)]
pub enum Friction {
    /// The quadratic cone.
    Cone,
    /// The four-sided pyramid.
    Pyramid,
}

/// `contact_rows: knots | coefficients`.
#[derive(Clone, Debug)]
pub enum ContactRows {
    /// Rows at the knots (within 1e-8) plus the drift's enclosure over every interval; the
    /// default.
    Knots,
    /// The paper's Taylor-coefficient rows.
    Coefficients,
}

/// `working_set: off | on`.
#[derive(Clone, Copy, Debug)]
pub enum WorkingSet {
    /// Every row goes to Ipopt.
    Off,
    /// Exchange method: only the rows that can bind.
    On,
}

/// `beta: fixed | free(lo..hi)`.
#[derive(Clone, Debug)]
pub enum Beta {
    /// All betas 1.
    Fixed,
    /// Optimised in a range.
    Free(Range),
}

/// `options { ... };` (absent keys keep the defaults).
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// Taylor order.
    pub order: Option<(usize, Span)>,
    /// Contact equalities on coefficients `0..=ne`.
    pub ne: Option<(usize, Span)>,
    /// Band of the contact coefficient rows (m or rad).
    pub contact_tolerance: Option<Num>,
    /// Band of the base wrench in a flight phase (N and N m).
    pub flight_tolerance: Option<Num>,
    /// Largest distance of a stance contact's points from their place (m).
    pub drift: Option<Num>,
    /// Enclosure mode.
    pub enclosure: Option<Enclosure>,
    /// URDF position limits on or off.
    pub position_limits: Option<bool>,
    /// URDF velocity limits on or off.
    pub velocity_limits: Option<bool>,
    /// URDF effort limits on or off.
    pub torque_limits: Option<bool>,
    /// The start moved onto the equality rows, or not.
    pub project_start: Option<bool>,
    /// Forces continuous where the stance changes, or not.
    pub force_continuity: Option<bool>,
    /// Beta handling.
    pub beta: Option<Beta>,
    /// Verifier samples per interval.
    pub verifier_samples: Option<(usize, Span)>,
    /// Exact or limited-memory Hessian.
    pub hessian: Option<Hessian>,
    /// Friction model.
    pub friction: Option<Friction>,
    /// How contact equalities become rows.
    pub contact_rows: Option<ContactRows>,
    /// Working-set solve.
    pub working_set: Option<WorkingSet>,
    /// Refinement rounds.
    pub refine: Option<(usize, Span)>,
}

/// A solver option value.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverValue {
    /// Integer (`max_iter: 200`).
    Int(i64),
    /// Number (`tol: 1e-8`).
    Num(f64),
    /// String (`linear_solver: "mumps"`).
    Str(String),
}

/// `solver { max_iter: 200, tol: 1e-8, print_level: 0 };`
#[derive(Clone, Debug)]
pub struct Solver {
    /// Ipopt option names and values, in order.
    pub entries: Vec<(Name, SolverValue)>,
}

impl Solver {
    /// The options as `(name, value)` strings, e.g. `("max_iter", "200")`.
    #[allow(dead_code)] // used by the parser's tests
    pub fn as_strings(&self) -> Vec<(String, String)> {
        self.entries
            .iter()
            .map(|(n, v)| {
                let v = match v {
                    SolverValue::Int(i) => i.to_string(),
                    SolverValue::Num(x) => format!("{x:?}"),
                    SolverValue::Str(s) => s.clone(),
                };
                (n.value.clone(), v)
            })
            .collect()
    }
}

/// A whole `motion!` specification.
#[derive(Clone, Debug, Default)]
pub struct Spec {
    /// Problem name (the URDF robot name when absent).
    pub name: Option<syn::LitStr>,
    /// The robot (required).
    pub robot: Option<Robot>,
    /// `lock { joint: value, ... };`: joints welded at a value (`Model::locked`).
    pub lock: Option<Vec<(Name, Num)>>,
    /// `without [joint, ...];`: the bodies these joints move, and all below, left out
    /// (`Model::without_subtree`).
    pub without: Vec<Name>,
    /// Surfaces, in order.
    pub surfaces: Vec<Surface>,
    /// Contacts, in order.
    pub contacts: Vec<Contact>,
    /// Phases, in time order.
    pub phases: Vec<Phase>,
    /// Constraints, in order.
    pub constraints: Vec<Constraint>,
    /// Obstacle boxes, in order.
    pub obstacles: Vec<clearance::Obstacle>,
    /// Collision shapes declared for links, in order.
    pub collisions: Vec<clearance::Collision>,
    /// Clearance constraints, in order.
    pub avoids: Vec<clearance::Avoid>,
    /// Cost weights.
    pub cost: Option<Cost>,
    /// Problem options.
    pub options: Option<Options>,
    /// Solver options.
    pub solver: Option<Solver>,
    /// `initial posture { dof: value, ... };` (other dofs zero).
    pub initial: Option<Vec<(Name, Num)>>,
    /// `initial keyframes { ... }`: the posture is the keyframes' reference.
    pub initial_keyframes: bool,
}
