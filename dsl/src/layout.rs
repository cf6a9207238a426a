//! The decision vector (paper Eq. 11): `[control points | beta | durations | floating]`, then
//! the separating planes of clearance against boxes (beyond the paper).
//!
//! Control points are stored phase by phase, dof by dof. Phase 0 owns all `m_0 = n_0 + 3`
//! control points of each dof; every later phase owns only its last `m_j - 3 = n_j`, because
//! its first three are computed from the previous phase (C2 junction). One beta per active
//! contact per phase except the first of each phase (the forces are invariant to scaling all
//! betas, so one is fixed at 1 to remove that direction); with continuous forces
//! (`Options::force_continuity`) a contact carried over from the previous phase shares its
//! beta there instead, and then fixes the phase's scale. One duration per free-duration
//! phase. One variable per floating component per stance. Six variables (`[n+; n-]`, see
//! [`mcmotion_core::collision::ball_plane`]) per separating plane: one per shape of a link-box
//! clearance pair per interval of the phases it covers.

use crate::problem::{Beta, Duration, Resolved};

/// A named block of the decision vector, for summaries.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// Block name.
    pub name: String,
    /// First index.
    pub start: usize,
    /// Number of variables.
    pub len: usize,
}

/// Where each unknown of the problem sits in the decision vector.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Number of variables.
    pub n: usize,
    /// Number of dofs.
    pub nv: usize,
    /// Knot spans per phase.
    pub spans: Vec<usize>,
    /// Index of the first owned control point of (phase, dof 0).
    ctrl_start: Vec<usize>,
    /// `beta[phase][slot]`: variable of the slot-th active contact's beta, if optimised (the
    /// same variable in consecutive phases of a contact where forces are continuous).
    pub beta: Vec<Vec<Option<usize>>>,
    /// `duration[phase]`: variable of the duration, if free.
    pub duration: Vec<Option<usize>>,
    /// `floating[stance][component]`: variable of a floating component.
    pub floating: Vec<[Option<usize>; 6]>,
    /// `planes[phase][interval][p]`: first of the 6 variables of the separating plane of the
    /// `p`-th plane of `Clearances::planes_in(phase)` on that interval.
    pub planes: Vec<Vec<Vec<usize>>>,
    /// The blocks, in order.
    pub blocks: Vec<Block>,
}

impl Layout {
    /// The betas of phase `j`'s active contacts at `x` (1 where a beta is not a variable).
    pub fn betas(&self, j: usize, x: &[f64]) -> Vec<f64> {
        self.beta[j]
            .iter()
            .map(|b| b.map_or(1.0, |v| x[v]))
            .collect()
    }

    /// Lays out the variables of a resolved problem.
    // Why long: the variables are numbered in one pass in the order of the paper's
    // Eq. 11; every block shares the running index.
    pub fn new(r: &Resolved) -> Layout {
        let nv = r.model.nv();
        let spans: Vec<usize> = r.phases.iter().map(|p| p.count()).collect();
        let mut n = 0;
        let mut blocks = Vec::new();
        let mut ctrl_start = Vec::new();
        for (j, p) in r.phases.iter().enumerate() {
            let owned = if j == 0 { spans[0] + 3 } else { spans[j] };
            ctrl_start.push(n);
            blocks.push(Block {
                name: format!("control points of {}", p.name),
                start: n,
                len: owned * nv,
            });
            n += owned * nv;
        }
        let mut beta = Vec::new();
        let start = n;
        for (j, contacts) in r.phase_contacts.iter().enumerate() {
            // With continuous forces a contact carried over from the previous phase keeps its
            // beta there (`interval::presence`), and that fixes the phase's scale.
            let before = (j.checked_sub(1))
                .filter(|_| r.options.force_continuity)
                .map(|i| (&r.phase_contacts[i], &beta[i]));
            let carried = |c: usize| {
                before.and_then(|(o, b): (&Vec<usize>, &Vec<Option<usize>>)| {
                    o.iter().position(|&x| x == c).map(|s| b[s])
                })
            };
            let scaled = contacts.iter().any(|&c| carried(c).is_some());
            let row: Vec<Option<usize>> = (contacts.iter().enumerate())
                .map(|(slot, &c)| match (carried(c), r.options.beta) {
                    (Some(shared), _) => shared,
                    (None, Beta::Optimised { .. }) if slot > 0 || scaled => {
                        n += 1;
                        Some(n - 1)
                    }
                    _ => None,
                })
                .collect();
            beta.push(row);
        }
        blocks.push(Block {
            name: "beta".into(),
            start,
            len: n - start,
        });
        let start = n;
        let duration = r
            .phases
            .iter()
            .map(|p| match p.duration {
                Duration::Free { .. } => {
                    n += 1;
                    Some(n - 1)
                }
                Duration::Fixed(_) => None,
            })
            .collect();
        blocks.push(Block {
            name: "durations".into(),
            start,
            len: n - start,
        });
        let start = n;
        let floating = r
            .stances
            .iter()
            .map(|s| {
                std::array::from_fn(|k| {
                    r.contacts[s.contact].target[k].is_floating().then(|| {
                        n += 1;
                        n - 1
                    })
                })
            })
            .collect();
        blocks.push(Block {
            name: "floating contact components".into(),
            start,
            len: n - start,
        });
        let start = n;
        let planes = (0..r.phases.len())
            .map(|j| {
                let count = r.clearance.planes_in(j).len();
                (0..spans[j])
                    .map(|_| {
                        (0..count)
                            .map(|_| {
                                n += 6;
                                n - 6
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        // Listed only when there are some, so summaries without clearance stay as they were.
        if n > start {
            blocks.push(Block {
                name: "separating planes".into(),
                start,
                len: n - start,
            });
        }
        Layout {
            n,
            nv,
            spans,
            ctrl_start,
            beta,
            duration,
            floating,
            planes,
            blocks,
        }
    }

    /// Number of control points of each dof in phase `j`.
    pub fn n_ctrl(&self, j: usize) -> usize {
        self.spans[j] + 3
    }

    /// The variable of control point `i` of dof `d` in phase `j`, or `None` if the C2
    /// junction computes it.
    pub fn ctrl_var(&self, j: usize, d: usize, i: usize) -> Option<usize> {
        let first = if j == 0 { 0 } else { 3 };
        (i >= first).then(|| {
            let owned = self.n_ctrl(j) - first;
            self.ctrl_start[j] + d * owned + (i - first)
        })
    }

    /// Every owned control point as `(phase, dof, index, variable)`, phase by phase, dof by
    /// dof, in index order (the computed ones of the C2 junction left out).
    pub fn owned_ctrl(&self) -> impl Iterator<Item = (usize, usize, usize, usize)> + '_ {
        (0..self.spans.len()).flat_map(move |j| {
            (0..self.nv).flat_map(move |d| {
                (0..self.n_ctrl(j))
                    .filter_map(move |i| self.ctrl_var(j, d, i).map(|v| (j, d, i, v)))
            })
        })
    }
}
