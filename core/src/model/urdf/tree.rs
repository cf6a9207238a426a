//! The URDF's kinematic tree: names resolved to indices, and every way it can fail to be a tree.

use super::parse::{LinkRef, Robot};
use super::Fail;
use std::collections::HashMap;

/// Links and joints of a URDF as an index tree (indices into [`Robot::links`] / [`Robot::joints`]).
pub(super) struct Tree {
    /// The one link without a parent joint.
    pub root: usize,
    /// Child joints of each link, in document order.
    pub children: Vec<Vec<usize>>,
    /// Parent and child link of each joint.
    pub ends: Vec<(usize, usize)>,
}

impl Tree {
    /// Resolves names and checks that the links and joints form exactly one tree.
    // Why long: every way a URDF can fail to be one tree is checked in order, each with
    // its message.
    pub fn new(robot: &Robot) -> Result<Tree, Fail> {
        let links = unique_names("link", robot.links.iter().map(|l| (l.name.as_str(), l.pos)))?;
        unique_names(
            "joint",
            robot.joints.iter().map(|j| (j.name.as_str(), j.pos)),
        )?;
        if robot.links.is_empty() {
            return Err(Fail::invalid(
                robot.pos,
                "the robot has no links".to_string(),
            ));
        }
        let find = |joint: &str, role: &str, link: &LinkRef| {
            links.get(link.link.as_str()).copied().ok_or_else(|| {
                Fail::invalid(
                    link.pos,
                    format!(
                        "joint `{joint}`: {role} link `{}` does not exist",
                        link.link
                    ),
                )
            })
        };
        let mut ends = Vec::with_capacity(robot.joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
        let mut children = vec![Vec::new(); robot.links.len()];
        for (j, joint) in robot.joints.iter().enumerate() {
            let parent = find(&joint.name, "parent", &joint.parent)?;
            let child = find(&joint.name, "child", &joint.child)?;
            if let Some(other) = parent_joint[child] {
                return Err(Fail::invalid(
                    joint.child.pos,
                    format!(
                        "link `{}` has two parent joints: `{}` and `{}`",
                        robot.links[child].name, robot.joints[other].name, joint.name
                    ),
                ));
            }
            parent_joint[child] = Some(j);
            children[parent].push(j);
            ends.push((parent, child));
        }
        let roots: Vec<usize> = (0..robot.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        let root = match roots[..] {
            [root] => root,
            [] => {
                let (pos, text) = cycle(robot, &parent_joint, &ends, 0);
                return Err(Fail::invalid(
                    pos,
                    format!("no root link (every link is some joint's child): {text}"),
                ));
            }
            _ => {
                let names: Vec<String> = roots
                    .iter()
                    .map(|&l| format!("`{}`", robot.links[l].name))
                    .collect();
                return Err(Fail::invalid(
                    robot.links[roots[1]].pos,
                    format!(
                        "{} root links (links without a parent joint), expected one: {}",
                        roots.len(),
                        names.join(", ")
                    ),
                ));
            }
        };
        // With one root and at most one parent per link, a link the root cannot reach lies
        // on (or below) a cycle.
        let mut reached = vec![false; robot.links.len()];
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            reached[l] = true;
            stack.extend(children[l].iter().map(|&j| ends[j].1));
        }
        if let Some(lost) = reached.iter().position(|r| !r) {
            let (pos, text) = cycle(robot, &parent_joint, &ends, lost);
            return Err(Fail::invalid(
                pos,
                format!(
                    "{text}, not connected to root link `{}`",
                    robot.links[root].name
                ),
            ));
        }
        Ok(Tree {
            root,
            children,
            ends,
        })
    }
}

/// Name -> index; a repeated name is an error at its second occurrence.
fn unique_names<'a>(
    what: &str,
    names: impl Iterator<Item = (&'a str, usize)>,
) -> Result<HashMap<&'a str, usize>, Fail> {
    let mut map = HashMap::new();
    for (i, (name, pos)) in names.enumerate() {
        if map.insert(name, i).is_some() {
            return Err(Fail::invalid(
                pos,
                format!("duplicate {what} name `{name}`"),
            ));
        }
    }
    Ok(map)
}

/// Describes the cycle reached by walking up parent joints from `start` (every link on the way
/// must have a parent joint), and gives the offset of one of its joints.
fn cycle(
    robot: &Robot,
    parent_joint: &[Option<usize>],
    ends: &[(usize, usize)],
    start: usize,
) -> (usize, String) {
    let mut seen = vec![false; parent_joint.len()];
    let mut l = start;
    while !seen[l] {
        seen[l] = true;
        l = parent_joint[l].map_or(l, |j| ends[j].0);
    }
    // `l` is on the cycle: walk it once more to name it.
    let first = l;
    let pos = parent_joint[l].map_or(robot.pos, |j| robot.joints[j].pos);
    let mut text = format!("kinematic cycle: link `{}`", robot.links[l].name);
    while let Some(j) = parent_joint[l] {
        l = ends[j].0;
        text += &format!(
            " <- joint `{}` <- link `{}`",
            robot.joints[j].name, robot.links[l].name
        );
        if l == first {
            break;
        }
    }
    (pos, text)
}
