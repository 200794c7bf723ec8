//! The URDF a viewer draws: the published robot's carries every visual mesh as a `data:` URI
//! (glTF packed into a well-formed GLB, STL as it is) and no `package://` or collision element;
//! a URDF without meshes (the primitive robot's) is unchanged.

use base64::Engine;
use robot::robots::{resolve, PRIMITIVE, PUBLISHED};

/// The `data:` URIs of `text`'s mesh filenames: media type and decoded bytes.
fn embedded(text: &str) -> Vec<(String, Vec<u8>)> {
    text.split("filename=\"data:")
        .skip(1)
        .map(|rest| {
            let uri = &rest[..rest.find('"').expect("closing quote")];
            let (media, data) = uri.split_once(";base64,").expect("base64 data");
            let bytes = base64::engine::general_purpose::STANDARD
                .decode(data)
                .expect("valid base64");
            (media.to_string(), bytes)
        })
        .collect()
}

#[test]
fn the_published_robots_display_urdf_carries_its_visual_meshes() {
    let robot = resolve(PUBLISHED).expect("the published robot");
    let text = robot.display_urdf().expect("display URDF");
    assert!(
        !text.contains("filename=\"package://"),
        "a package:// mesh is left"
    );
    assert!(!text.contains("<collision"), "a collision element is left");
    let visuals: usize = robot.urdf.links.iter().map(|l| l.visual.len()).sum();
    let meshes = embedded(&text);
    assert_eq!(meshes.len(), visuals, "one data: URI per visual mesh");
    for (media, bytes) in &meshes {
        match media.as_str() {
            "model/gltf-binary" => {
                assert_eq!(&bytes[..4], b"glTF");
                let total = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
                assert_eq!(total as usize, bytes.len(), "GLB length header");
                assert_eq!(&bytes[16..20], b"JSON");
                let json_len = u32::from_le_bytes(bytes[12..16].try_into().expect("4 bytes"));
                let json: serde_json::Value =
                    serde_json::from_slice(&bytes[20..20 + json_len as usize]).expect("JSON chunk");
                assert!(
                    json["buffers"][0].get("uri").is_none(),
                    "the buffer is packed in"
                );
                let bin_at = 20 + json_len as usize;
                assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
            }
            "model/stl" => assert!(bytes.len() > 84, "an STL of {} bytes", bytes.len()),
            other => panic!("unexpected media type {other}"),
        }
    }
    // The XML still parses, with the same links and joints.
    let parsed = robot::urdf_rs::read_from_string(&text).expect("parses");
    assert_eq!(parsed.links.len(), robot.urdf.links.len());
    assert_eq!(parsed.joints.len(), robot.urdf.joints.len());
}

#[test]
fn a_urdf_without_meshes_is_drawn_as_written() {
    let robot = resolve(PRIMITIVE).expect("the primitive robot");
    assert_eq!(
        &*robot.display_urdf().expect("display URDF"),
        robot.urdf_text
    );
}
