//! Collision meshes read from STL (binary and ASCII) and OBJ: shared vertices, polygons split into
//! triangles, and malformed files refused with the file and the line named.

use std::path::{Path, PathBuf};

use robot::mesh_file::{parse, read_bytes, MeshFileError, MAX_MESH_BYTES};

/// A unit tetrahedron's four faces as binary STL.
fn binary_stl() -> Vec<u8> {
    let p = [
        [0.0f32, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mut bytes = b"solid looks like ASCII but is binary".to_vec();
    bytes.resize(80, b' ');
    bytes.extend((faces.len() as u32).to_le_bytes());
    for f in faces {
        bytes.extend([0u8; 12]); // normal
        for i in f {
            for v in p[i] {
                bytes.extend(v.to_le_bytes());
            }
        }
        bytes.extend([0u8; 2]);
    }
    bytes
}

#[test]
fn a_binary_stl_shares_its_corners() {
    let mesh = parse(Path::new("t.STL"), &binary_stl()).expect("binary STL");
    assert_eq!(mesh.vertices.len(), 4);
    assert_eq!(mesh.triangles.len(), 4);
}

#[test]
fn an_ascii_stl_and_an_obj_give_the_same_triangles() {
    let ascii = "solid t\n facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n  endloop\n endfacet\nendsolid t\n";
    let stl = parse(Path::new("t.stl"), ascii.as_bytes()).expect("ASCII STL");
    assert_eq!(
        stl.vertices,
        vec![[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
    );
    assert_eq!(stl.triangles, vec![[0, 1, 2]]);
    // A quad as v//vn entries with a negative index: two triangles over four vertices.
    let obj = "# quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 -1//1\n";
    let mesh = parse(Path::new("q.obj"), obj.as_bytes()).expect("OBJ");
    assert_eq!(mesh.vertices.len(), 4);
    assert_eq!(mesh.triangles, vec![[0, 1, 2], [0, 2, 3]]);
}

#[test]
fn malformed_meshes_are_refused_naming_the_file_and_line() {
    let cases: [(&str, &[u8], &str); 5] = [
        (
            "a.obj",
            b"v 0 0 0\nv 1 0 0\nf 1 2 3\n",
            "face index out of bounds (2) (a.obj:",
        ),
        (
            "b.obj",
            b"v 0 0 x\n",
            "error while parsing a float (b.obj:1:",
        ),
        ("c.obj", b"# nothing\n", "no triangles"),
        (
            "d.stl",
            &[0u8; 90],
            "not valid ASCII STL and size is invalid as binary STL",
        ),
        (
            "e.obj",
            b"v 0 0 NaN\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
            "not finite",
        ),
    ];
    for (name, bytes, expected) in cases {
        let message = match parse(Path::new(name), bytes) {
            Err(e @ MeshFileError::Malformed { .. }) => e.to_string(),
            other => panic!("{name}: expected malformed, got {other:?}"),
        };
        assert!(message.starts_with(&format!("mesh {name}")), "{message}");
        assert!(message.contains(expected), "{name}: {message}");
    }
    assert!(matches!(
        parse(Path::new("v.gltf"), b"{}"),
        Err(MeshFileError::Unsupported { .. })
    ));
}

#[test]
fn a_mesh_file_too_large_or_missing_is_refused() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robot-mesh-file");
    std::fs::create_dir_all(&dir).expect("mkdir");
    let big = dir.join("big.stl");
    let file = std::fs::File::create(&big).expect("create");
    // Sparse: the size is checked before anything is read.
    file.set_len(MAX_MESH_BYTES + 1).expect("set_len");
    assert!(matches!(
        read_bytes(&big),
        Err(MeshFileError::TooLarge { .. })
    ));
    assert!(matches!(
        read_bytes(&dir.join("none.stl")),
        Err(MeshFileError::Read { .. })
    ));
}
