//! The Foxglove layout shipped with the crate is valid JSON, loads the URDF from the shipped
//! file and shows only topics the recorder writes.

use logs::topics;

#[test]
fn the_layout_names_real_topics_and_the_urdf() {
    let text = include_str!("../foxglove-layout.json");
    let layout: serde_json::Value = serde_json::from_str(text).expect("valid JSON");
    let panels = layout["configById"].as_object().expect("panels");
    let urdf = &panels["3D!scene"]["layers"]["urdf-iiwa14-rg2"];
    assert_eq!(urdf["layerId"], "foxglove.Urdf");
    assert_eq!(urdf["filePath"], robot::description::IIWA14_RG2_URDF_PATH);
    let known: Vec<String> = topics::FIXED_TOPICS
        .iter()
        .map(|(t, _)| t.to_string())
        .chain((1..=4).map(topics::field_topic))
        .collect();
    let mut paths: Vec<String> = panels["3D!scene"]["topics"]
        .as_object()
        .expect("topics")
        .keys()
        .cloned()
        .collect();
    for plot in ["Plot!profile", "Plot!time"] {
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
    for path in paths {
        let topic = path.split('.').next().unwrap_or_default();
        assert!(
            known.iter().any(|k| k == topic),
            "{path} is not a recorded topic"
        );
    }
    assert_eq!(panels["Plot!profile"]["xAxisVal"], "index");
    assert_eq!(panels["Plot!profile"]["paths"][0]["value"], "/fields/nf4.u");
}
