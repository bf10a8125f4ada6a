//! Which camera of a glTF file a scene camera is, and how `--camera` names one.
//!
//! The importer lists a file's perspective cameras in its traversal order (depth first in
//! document order over the default scene), which need not be the file's own numbering: a
//! city model's first listed camera can be its `cameras[13]`, on node 212. So each listed
//! camera keeps its glTF camera index and its node, and a selector names a camera by:
//! 1. its name (an exact match wins, so a camera may be called `2` or `#1`);
//! 2. `#N`: the file's camera N (`cameras[N]`);
//! 3. `node:N`: the camera on node N;
//! 4. a bare number: its position in the list (`lookdev cameras`' first column).
//!
//! In a scene of several files the indices are each file's own; a selector picks the first
//! camera in the list that matches.

/// A listed camera as the command line names it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CameraId {
    /// The camera's name, else its node's, else `camera N` (N its position in the list).
    pub name: String,
    /// Its index in the file's `cameras` array (`--camera '#N'`).
    pub gltf_camera: usize,
    /// The index of the node that carries it (`--camera node:N`).
    pub node: usize,
    /// That node's name, where it has one.
    pub node_name: Option<String>,
}

impl CameraId {
    /// Where the file holds it: `glTF camera #13, node 212`, with the node's name after the
    /// node when it has one other than the camera's (`node 212 "rig"`).
    pub fn origin(&self) -> String {
        let node_name = match &self.node_name {
            Some(n) if *n != self.name => format!(" \"{n}\""),
            _ => String::new(),
        };
        format!("glTF camera #{}, node {}{node_name}", self.gltf_camera, self.node)
    }
}

/// The position in `cameras` of the camera `selector` names (see the module docs), or one
/// sentence listing the cameras there are.
pub fn pick_camera(selector: &str, cameras: &[&CameraId]) -> Result<usize, String> {
    let by_name = cameras.iter().position(|c| c.name == selector);
    let text = selector.trim();
    let number = |digits: &str| digits.trim().parse::<usize>().ok();
    let found = by_name.or_else(|| {
        if let Some(n) = text.strip_prefix('#').and_then(number) {
            cameras.iter().position(|c| c.gltf_camera == n)
        } else if let Some(n) = text.strip_prefix("node:").and_then(number) {
            cameras.iter().position(|c| c.node == n)
        } else {
            number(text).filter(|&i| i < cameras.len())
        }
    });
    found.ok_or_else(|| {
        if cameras.is_empty() {
            return format!("no camera \"{selector}\": the scene has no cameras of its own");
        }
        let listed: Vec<String> =
            cameras.iter().enumerate().map(|(i, c)| format!("{i} \"{}\" ({})", c.name, c.origin())).collect();
        format!("no camera \"{selector}\": the cameras are {}", listed.join(", "))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(name: &str, gltf_camera: usize, node: usize, node_name: Option<&str>) -> CameraId {
        CameraId { name: name.into(), gltf_camera, node, node_name: node_name.map(str::to_string) }
    }

    #[test]
    fn a_selector_is_a_name_a_gltf_index_a_node_or_a_position() {
        let list = [id("street", 13, 212, Some("street")), id("2", 0, 5, Some("rig")), id("#0", 1, 7, None)];
        let cameras: Vec<&CameraId> = list.iter().collect();
        let pick = |s: &str| pick_camera(s, &cameras);
        assert_eq!(pick("street"), Ok(0));
        assert_eq!(pick("#13"), Ok(0));
        assert_eq!(pick("node:212"), Ok(0));
        assert_eq!(pick(" node: 5 "), Ok(1));
        assert_eq!(pick("#1"), Ok(2));
        assert_eq!(pick("1"), Ok(1), "a bare number is the position in the list");
        assert_eq!(pick("2"), Ok(1), "an exact name wins over a position");
        assert_eq!(pick("#0"), Ok(2), "an exact name wins over a glTF index");
        let err = pick("#9").unwrap_err();
        assert_eq!(
            err,
            "no camera \"#9\": the cameras are 0 \"street\" (glTF camera #13, node 212), \
             1 \"2\" (glTF camera #0, node 5 \"rig\"), 2 \"#0\" (glTF camera #1, node 7)"
        );
        assert!(pick("node:8").is_err() && pick("3").is_err() && pick("node:x").is_err());
        assert_eq!(pick_camera("0", &[]).unwrap_err(), "no camera \"0\": the scene has no cameras of its own");
    }
}
