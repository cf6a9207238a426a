//! The `motion!` proc-macro DSL of mcmotion: a multi-contact motion problem written like a
//! problem statement, checked at compile time against the robot's URDF, and expanded into the
//! builder calls of `mcmotion::problem::Problem`.
//!
//! Use it through the `mcmotion` crate (`mcmotion::motion!`); the expansion names `::mcmotion`.
//!
//! The pipeline is `parse` (syn, into the `model` tree) → `check` (against the model read
//! from the URDF; every error spanned at the user's tokens) → `expand` (quote).
#![deny(missing_docs)]

mod attribute;
mod check;
mod expand;
mod model;
mod parse;

#[cfg(test)]
mod tests;

use proc_macro2::TokenStream;
use std::path::{Path, PathBuf};

/// Environment variable that, when set, replaces `CARGO_MANIFEST_DIR` as the directory URDF
/// paths are relative to. Only for the compile-fail tests, which trybuild builds from a
/// generated crate elsewhere.
const MANIFEST_OVERRIDE: &str = "MCMOTION_MACROS_MANIFEST_DIR";

/// Parses, checks and expands `input`, with URDF paths relative to `manifest_dir`.
fn run(input: TokenStream, manifest_dir: &Path) -> syn::Result<TokenStream> {
    let spec: model::Spec = syn::parse2(input)?;
    let checked = check::check(&spec, manifest_dir)?;
    Ok(expand::expand(&spec, &checked))
}

fn manifest_dir() -> PathBuf {
    std::env::var_os(MANIFEST_OVERRIDE)
        .or_else(|| std::env::var_os("CARGO_MANIFEST_DIR"))
        .map(PathBuf::from)
        .unwrap_or_default()
}

/// Builds a `mcmotion::problem::Problem` from a problem statement.
///
/// The robot's URDF is read **at compile time** (its path is relative to the directory of the
/// calling crate's `Cargo.toml`), every name is checked against it, and the URDF is embedded
/// with `include_str!`, so editing it re-runs the checks and the program does not need the
/// file at run time. Runtime validation (geometry of stances, ...) is still done by
/// `Problem::resolve`.
///
/// ```
/// let problem: mcmotion::problem::Problem = mcmotion::motion! {
///     name "step onto a platform";
///     robot "../tests/data/robots/biped.urdf" with free_flyer;
///     surface ground at (0.0, 0.0, 0.0) friction 0.8;
///     surface platform at (0.35, -0.1, 0.15) friction 0.6 extent (0.4, 0.6, 0.15);
///     contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
///     contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
///     contact right_up: r_sole on platform, points rectangle(0.16, 0.08),
///         x free(-0.1..0.1), y free(-0.1..0.1), yaw free(-0.3..0.3);
///     phase stand: 0.8 s, 6 intervals, contacts [left_foot, right_foot];
///     phase shift: 0.5..2.0 s, contacts unchanged;          // intervals chosen by mcmotion
///     phase swing: 0.5..1.5 s, contacts [left_foot];
///     phase land: 1.0 s, 6 intervals, contacts [left_foot, right_up];
///     constraint base_wrench.fz in 300.0..400.0 during [shift];
///     constraint com.z in 0.5..0.9;
///     constraint frame torso.pitch <= 0.3;
///     constraint dof l_knee in 0.0..2.0 during [swing, land];
///     constraint rest at start of stand;
///     constraint posture at end of shift { l_knee: 0.3, r_knee: 0.3 };
///     constraint frame r_sole.z at end of swing = 0.25;
///     cost { time: 5.0, torque: 1e-2, jerk: 1e-6 };
///     options { order: 4, ne: 2, enclosure: bernstein /* extrema | grid(5) */ };
///     initial posture { base_z: 0.75 };
/// };
/// assert_eq!(problem.phases.len(), 4);
/// assert_eq!(problem.phases[1].contacts, ["left_foot", "right_foot"]);
/// assert_eq!((problem.phases[0].intervals, problem.phases[1].intervals), (Some(6), None));
/// ```
///
/// # Grammar
///
/// Items, each ending with `;`, in any order (phases in time order). `NAME` is an identifier
/// or a string literal (for URDF names such as `"base_link-base_fixed_joint"`). `NUM` is a
/// literal (`0.8`, `-2`, `1e-6`) or a braced `f64` expression `{ 0.5 * L }` (evaluated at
/// run time, not checked). A range `lo..hi` is **closed** (`lo <= v <= hi`); an end left out is
/// unbounded (`lo..`, `..hi`).
///
/// ```text
/// name        "problem name"                              (default: the URDF robot name)
/// robot       "path.urdf" [with free_flyer | with fixed_base]        (required; free_flyer)
/// lock        { JOINT: NUM, ... }       (joints welded at these values: a reduced model)
/// without     [JOINT, ...]              (the bodies these joints move, and all below, left out)
/// surface     NAME at (x, y, z) [rpy (r, p, y)] friction NUM [extent (lx, ly, lz)]
/// contact     NAME: FRAME on SURFACE, points POINTS {, CLAUSE}
///   POINTS    rectangle(lx, ly) [centred (x, y, z)]  |  [(x, y, z), ...]
///   CLAUSE    at (x, y, z) | rpy (r, p, y) | COMP = NUM | COMP free [(lo..hi)] | friction NUM
///   COMP      x | y | z | roll | pitch | yaw        (target pose of FRAME in SURFACE's frame)
/// phase       NAME: NUM s | lo..hi s, [N intervals,] contacts [CONTACT, ...] | contacts unchanged
///             (without `N intervals` mcmotion chooses the count from the start motion;
///             `contacts []` on a free-flyer is a flight phase, between two phases in contact)
/// constraint  QUANTITY in lo..hi [during [PHASE, ...]]    (all phases without `during`)
/// constraint  QUANTITY >= NUM [during [..]]   |   QUANTITY <= NUM [during [..]]
///   QUANTITY  base_wrench.(mx|my|mz|fx|fy|fz) | com.(x|y|z) | frame FRAME.COMP | dof DOF
///             | custom PATH    (a function registered with `#[mcmotion::constraint]`, in scope
///                              at the call site; only its syntax is checked at compile time)
/// constraint  rest at (start|end) of PHASE
/// constraint  posture at (start|end) of PHASE { DOF: NUM, ... }
/// constraint  dof DOF at (start|end) of PHASE = NUM
/// constraint  frame FRAME.(x|y|z) at (start|end) of PHASE = NUM
/// constraint  frame FRAME at (start|end) of PHASE = (NUM | _, NUM | _, NUM | _)
/// obstacle    NAME at (x, y, z) [rpy (r, p, y)] size (lx, ly, lz)       (a box to keep clear of)
/// collision   LINK: SHAPE [at (x, y, z)] [rpy (r, p, y)]  (replaces the URDF's for LINK)
///   SHAPE     sphere(r) | capsule(r, length) | cylinder(r, length) | box(lx, ly, lz)
/// avoid       LINK with OBSTACLE | SURFACE min NUM [during [PHASE, ...]]
///                              (a surface's box is its `extent`, below its frame)
/// avoid       self [min NUM] [pairs [(LINK, LINK), ...]] [except [(LINK, LINK), ...]]
///                  [during [..]]   (without `pairs`: every pair of links with shapes that
///                                   are not on one body or parent and child; min 0)
/// cost        { time: NUM, torque: NUM, jerk: NUM }                   (any subset)
/// options     { order: N, ne: N, contact_tolerance: NUM, flight_tolerance: NUM, drift: NUM,
///               enclosure: bernstein | extrema | grid(N),
///               beta: fixed | free(lo..hi), position_limits: BOOL, velocity_limits: BOOL,
///               torque_limits: BOOL, verifier_samples: N,
///               hessian: exact | single | limited_memory, friction: cone | pyramid,
///               contact_rows: knots | coefficients,
///               working_set: off | on, refine: N, project_start: BOOL,
///               force_continuity: BOOL }                              (any subset)
/// initial     posture { DOF: NUM, ... }                               (other dofs 0)
/// initial     keyframes { DOF: NUM, ... }    (static postures at the phase boundaries by
///                                          inverse kinematics near that posture)
/// solver      { ipopt_option: value, ... }     (Ipopt options of every solve of the problem,
///                                          over the caller's; `--ipopt` flags win)
/// ```
///
/// Dof names are the URDF joint names plus `base_x`, `base_y`, `base_z`, `base_roll`,
/// `base_pitch`, `base_yaw` for a free-flyer base. A contact kept from one phase to the next is
/// one stance (its floating components are shared), so two consecutive phases must have
/// different contacts unless the second says `contacts unchanged`.
///
/// # Compile-time checks
///
/// Unknown robot frames, dofs, surfaces, contacts and phases (with the nearest valid names);
/// duplicate surfaces, contacts, phases, contacts within a phase, dofs within a posture and
/// pose components within a contact; empty ranges (`free(0.6..0.3)`, `in 5.0..1.0`,
/// `2.0..0.5 s`) and `in ..`; non-positive durations, friction coefficients and rectangle
/// sides; negative cost weights; zero intervals; a stance of fewer than three contact
/// points; a free-flyer phase without contact that starts or ends the motion; a phase with
/// the same contacts as the one before it (without `contacts unchanged`); contacts or
/// base-wrench bounds on a fixed base; option values (`order` in 3..=8, `ne <= order`,
/// `grid(k >= 1)`, `verifier_samples >= 2`, beta bounds); an unreadable or invalid URDF.
/// Clearance: unknown links, obstacles and surfaces; an `avoid` on
/// a link with no collision shape or only meshes, or with a surface without an extent; a
/// `collision` shape on a link without mass; non-positive shape and obstacle sizes; negative
/// clearances.
#[proc_macro]
pub fn motion(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    match run(input.into(), &manifest_dir()) {
        Ok(ts) => ts.into(),
        // A block, so that several `compile_error!`s form one expression.
        Err(e) => {
            let errors = e.to_compile_error();
            quote::quote!({ #errors }).into()
        }
    }
}

/// Registers a generic function over the scalar as a custom constraint type, usable with
/// bounds over phases like the built-in quantities.
///
/// The function takes the interval context, `&mcmotion::custom::Context<S>`, and returns
/// the quantity to bound, `S`, for any `S: mcmotion::core::Scalar`. The attribute keeps the
/// function as it is and adds, under the same name, a registration type (an empty braced
/// struct: `knee_angle {}`) implementing `mcmotion::custom::ConstraintFn`, hence
/// `mcmotion::custom::CustomConstraint`, with the function monomorphised for every scalar
/// the library evaluates on (`f64` in the verifier, `Jet<_, K>` of values and of dual
/// gradients in the optimiser). Its report name is the function's name.
///
/// ```
/// use mcmotion::custom::Context;
/// use mcmotion::core::Scalar;
/// use mcmotion::problem::{ConstraintSpec, Scope};
///
/// /// The left knee angle (rad).
/// #[mcmotion::constraint]
/// fn knee_angle<S: Scalar>(ctx: &Context<S>) -> S {
///     ctx.q("l_knee")
/// }
///
/// /// Height of the torso above the centre of mass (m): anything computed from the context
/// /// (frame poses, the centre of mass, D2, contact forces, torques) can be bounded.
/// #[mcmotion::constraint]
/// fn torso_over_com<S: Scalar>(ctx: &Context<S>) -> S {
///     let [_, _, z] = ctx.frame_position("torso");
///     z - ctx.com()[2].clone()
/// }
///
/// // Builder API:
/// let c = ConstraintSpec::custom(knee_angle {}, 0.0, 0.8, Scope::phases(&["swing"]));
/// # let _ = (c, torso_over_com {});
///
/// // `motion!` (the path must be in scope where the macro is called):
/// let p = mcmotion::motion! {
///     robot "../tests/data/robots/biped.urdf" with free_flyer;
///     surface ground at (0.0, 0.0, 0.0) friction 0.8;
///     contact left_foot: l_sole on ground, points rectangle(0.16, 0.08), at (0.0, 0.1, 0.0);
///     contact right_foot: r_sole on ground, points rectangle(0.16, 0.08), at (0.0, -0.1, 0.0);
///     phase stand: 0.8 s, 4 intervals, contacts [left_foot, right_foot];
///     phase swing: 0.8 s, 4 intervals, contacts [left_foot];
///     constraint custom knee_angle in 0.0..0.8 during [swing];
///     constraint custom torso_over_com >= 0.0;
///     initial posture { base_z: 0.75 };
/// };
/// let r = p.resolve().unwrap();
/// assert_eq!(r.customs[0].label, "knee_angle");
/// ```
///
/// Names used through the context are checked when the problem is resolved (with the nearest
/// valid names on a typo); see `mcmotion::custom::Context` for every accessor.
///
/// The function must be a free function generic over exactly one type (the scalar), taking
/// one argument (the context) and returning a value.
#[proc_macro_attribute]
pub fn constraint(
    attr: proc_macro::TokenStream,
    item: proc_macro::TokenStream,
) -> proc_macro::TokenStream {
    match attribute::expand(attr.into(), item.into()) {
        Ok(ts) => ts.into(),
        Err(e) => e.to_compile_error().into(),
    }
}
