//! The Foxglove layout shipped with the crate is valid JSON, opens the 3D view with the arm
//! (the URDF of the recording's `/robot_description`), the frames, the hand and the fields, and
//! shows only topics and fields the recorder writes.

use logs::topics;

#[test]
fn the_layout_names_real_topics_and_the_urdf() {
    let text = include_str!("../foxglove-layout.json");
    let layout: serde_json::Value = serde_json::from_str(text).expect("valid JSON");
    let panels = layout["configById"].as_object().expect("panels");
    let scene = &panels["3D!scene"];
    // The arm comes from the recording's own /robot_description (no file path to set, in the
    // desktop app or the web app alike), so no custom URDF layer points at a file.
    assert_eq!(scene["topics"][topics::ROBOT_DESCRIPTION]["visible"], true);
    let layers = scene["layers"].as_object().expect("layers");
    assert!(
        layers.values().all(|l| l["layerId"] != "foxglove.Urdf"),
        "a URDF layer would load a second arm from a path"
    );
    // Every scene topic is shown in the 3D panel: the frames, the hand, the table, the fields.
    for topic in topics::SCENE_TOPICS {
        assert_eq!(scene["topics"][topic]["visible"], true, "{topic}");
    }
    let known: Vec<String> = topics::FIXED_TOPICS
        .iter()
        .map(|(t, _)| t.to_string())
        .chain((1..=4).map(topics::field_topic))
        .collect();
    let mut paths: Vec<String> = scene["topics"]
        .as_object()
        .expect("topics")
        .keys()
        .cloned()
        .collect();
    for plot in ["Plot!bump", "Plot!decision"] {
        for p in panels[plot]["paths"].as_array().expect("paths") {
            paths.push(p["value"].as_str().expect("path").to_string());
        }
    }
    paths.push(
        panels["Log!events"]["topicToRender"]
            .as_str()
            .expect("log topic")
            .to_string(),
    );
    paths.push(
        panels["RawMessages!decision"]["topicPath"]
            .as_str()
            .expect("raw messages topic")
            .to_string(),
    );
    for path in &paths {
        let topic = path.split('.').next().unwrap_or_default();
        assert!(
            known.iter().any(|k| k == topic),
            "{path} is not a recorded topic"
        );
    }
    // The message fields the plots read exist in the messages (by their prost names).
    assert!(paths.contains(&"/fields/nf4.bumps[0].centroid".to_string()));
    let decision = logs::messages::Decision::default();
    let _ = (
        decision.target_cm,
        decision.selected_frame,
        decision.intent_frame,
    );
    let bump = logs::messages::FieldBump::default();
    let _ = bump.centroid;
    // Every panel the layout tree names is configured.
    fn leaves(node: &serde_json::Value, out: &mut Vec<String>) {
        match node {
            serde_json::Value::String(s) => out.push(s.clone()),
            serde_json::Value::Object(o) => {
                for key in ["first", "second"] {
                    if let Some(child) = o.get(key) {
                        leaves(child, out);
                    }
                }
            }
            _ => {}
        }
    }
    let mut named = Vec::new();
    leaves(&layout["layout"], &mut named);
    named.sort();
    let mut configured: Vec<String> = panels.keys().cloned().collect();
    configured.sort();
    assert_eq!(named, configured);
}
