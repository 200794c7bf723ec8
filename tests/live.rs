//! `neatfield episode --live`: a client speaking the Foxglove WebSocket protocol (a small one on
//! tungstenite: JSON `serverInfo`/`advertise`, `subscribe`, binary message frames; subprotocol
//! `foxglove.sdk.v1`, the one the foxglove 0.30 server negotiates) watches the
//! episode; one connecting half-way gets the whole scene at once; a slow client changes neither
//! the episode's result nor its wall time. Only loopback, on a free port.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::io::{BufRead, BufReader};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use foxglove::messages::{FrameTransforms, SceneUpdate};
use prost::Message as _;
use serde_json::{json, Value};
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

mod common;
use common::neatfield;

/// The subprotocol: the foxglove 0.30 server accepts `foxglove.sdk.v1` and `foxglove.sdk.v1.1`
/// (schema table), not the older `foxglove.websocket.v1`.
const SUBPROTOCOL: &str = "foxglove.sdk.v1";

/// A running `neatfield episode --live=127.0.0.1:0 ...` and the address it serves.
struct Served {
    child: Child,
    address: String,
}

fn serve(args: &[&str]) -> Served {
    let mut child = Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(args)
        .args(["--live=127.0.0.1:0", "--json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run neatfield");
    let stderr = child.stderr.take().expect("stderr");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if let Some(rest) = line.strip_prefix("live view on ws://") {
                let address = rest.split_whitespace().next().unwrap_or_default();
                let _ = tx.send(address.to_string());
            }
        }
    });
    let address = rx
        .recv_timeout(Duration::from_secs(120))
        .expect("the live view's address on stderr");
    assert!(address.starts_with("127.0.0.1:"), "{address}");
    Served { child, address }
}

impl Served {
    /// Waits for the end; the episode's JSON without its wall time, and the wall time.
    fn finish(self) -> (Value, f64) {
        let out = self.child.wait_with_output().expect("wait");
        assert!(out.status.success(), "exit {:?}", out.status);
        without_wall_time(serde_json::from_slice(&out.stdout).expect("JSON"))
    }
}

fn without_wall_time(mut v: Value) -> (Value, f64) {
    let wall = v["wall_time_s"].as_f64().expect("wall_time_s");
    v.as_object_mut().expect("object").remove("wall_time_s");
    (v, wall)
}

/// One message received: topic, log time, payload.
type Received = (String, u64, Vec<u8>);

/// A Foxglove WebSocket client.
struct Viewer {
    ws: WebSocket<MaybeTlsStream<TcpStream>>,
    /// Advertised channels: id -> topic.
    channels: HashMap<u64, String>,
    /// Subscriptions: id -> topic.
    subscriptions: HashMap<u32, String>,
    subscribe_all: bool,
}

impl Viewer {
    fn connect(address: &str, subscribe_all: bool) -> Self {
        let mut request = format!("ws://{address}")
            .into_client_request()
            .expect("request");
        request.headers_mut().insert(
            "Sec-WebSocket-Protocol",
            SUBPROTOCOL.parse().expect("header"),
        );
        let (ws, response) = tungstenite::connect(request).expect("connect");
        assert_eq!(response.headers()["Sec-WebSocket-Protocol"], SUBPROTOCOL);
        if let MaybeTlsStream::Plain(s) = ws.get_ref() {
            s.set_read_timeout(Some(Duration::from_millis(50)))
                .expect("timeout");
        }
        Self {
            ws,
            channels: HashMap::new(),
            subscriptions: HashMap::new(),
            subscribe_all,
        }
    }

    fn subscribe(&mut self, channels: &[(u64, String)]) {
        let mut subs = Vec::new();
        for (id, topic) in channels {
            let sub = self.subscriptions.len() as u32 + 1;
            self.subscriptions.insert(sub, topic.clone());
            subs.push(json!({"id": sub, "channelId": id}));
        }
        if !subs.is_empty() {
            let text = json!({"op": "subscribe", "subscriptions": subs}).to_string();
            self.ws.send(Message::text(text)).expect("subscribe");
        }
    }

    /// Reads for `time`, subscribing to channels as they are advertised.
    fn pump(&mut self, time: Duration) -> Vec<Received> {
        let until = Instant::now() + time;
        let mut got = Vec::new();
        while Instant::now() < until {
            let message = match self.ws.read() {
                Ok(m) => m,
                Err(tungstenite::Error::Io(e))
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) =>
                {
                    continue
                }
                Err(_) => break, // the server closed
            };
            match message {
                Message::Text(text) => {
                    let v: Value = serde_json::from_str(&text).expect("JSON");
                    if v["op"] == "advertise" {
                        let mut new = Vec::new();
                        for c in v["channels"].as_array().expect("channels") {
                            let id = c["id"].as_u64().expect("id");
                            let topic = c["topic"].as_str().expect("topic").to_string();
                            assert_eq!(c["encoding"], "protobuf", "{topic}");
                            self.channels.insert(id, topic.clone());
                            new.push((id, topic));
                        }
                        if self.subscribe_all {
                            self.subscribe(&new);
                        }
                    }
                }
                Message::Binary(data) => {
                    assert_eq!(data[0], 0x01, "a message data frame");
                    let sub = u32::from_le_bytes(data[1..5].try_into().expect("4 bytes"));
                    let t = u64::from_le_bytes(data[5..13].try_into().expect("8 bytes"));
                    let topic = self.subscriptions.get(&sub).expect("a known subscription");
                    got.push((topic.clone(), t, data[13..].to_vec()));
                }
                _ => {}
            }
        }
        got
    }
}

fn by_topic(received: &[Received]) -> BTreeMap<&str, Vec<&Received>> {
    let mut m: BTreeMap<&str, Vec<&Received>> = BTreeMap::new();
    for r in received {
        m.entry(r.0.as_str()).or_default().push(r);
    }
    m
}

const S2L1: [&str; 8] = [
    "episode",
    "--genome",
    "paper-fig5",
    "--scenario",
    "table1-s2l1",
    "--seed",
    "1",
    "--speed",
];

#[test]
fn a_viewer_watches_live_and_one_joining_half_way_gets_the_whole_scene() {
    // table1-s2l1 lasts about 20 s: at 4x, 5 s.
    let served = serve(&[&S2L1[..], &["4"]].concat());
    let mut first = Viewer::connect(&served.address, true);
    let early = first.pump(Duration::from_millis(1500));
    let topics = by_topic(&early);
    let tf = topics.get("/tf").expect("/tf received");
    let decoded = FrameTransforms::decode(&tf[0].2[..]).expect("FrameTransforms");
    assert!(decoded
        .transforms
        .iter()
        .any(|t| t.parent_frame_id == "world"));
    let objects = topics
        .get("/scene/objects")
        .expect("/scene/objects received");
    for (_, t, payload) in objects {
        let update = SceneUpdate::decode(&payload[..]).expect("SceneUpdate");
        assert_eq!(update.entities.len(), 3, "every frame at {t} ns");
    }
    // Log times rise with the simulation.
    assert!(tf.windows(2).all(|w| w[0].1 <= w[1].1));
    drop(first); // a viewer that leaves changes nothing

    std::thread::sleep(Duration::from_millis(1000));
    let mut late = Viewer::connect(&served.address, false);
    let mut advertised = late.pump(Duration::from_millis(200));
    assert!(advertised.is_empty(), "nothing before subscribing");
    let all: Vec<(u64, String)> = late.channels.clone().into_iter().collect();
    late.subscribe(&all);
    let joined = Instant::now();
    advertised = late.pump(Duration::from_millis(300));
    let got = by_topic(&advertised);
    // Sent once at the start: only the latest message kept for new subscribers brings it.
    assert!(got.contains_key("/robot_description"), "{:?}", got.keys());
    let scene = |topic: &str| -> SceneUpdate {
        let m = got
            .get(topic)
            .unwrap_or_else(|| panic!("{topic} within {:?}", joined.elapsed()));
        SceneUpdate::decode(&m[0].2[..]).expect("SceneUpdate")
    };
    let ids = |u: &SceneUpdate| -> BTreeSet<String> {
        u.entities
            .iter()
            .map(|e| e.id.clone())
            .chain(u.deletions.iter().map(|d| d.id.clone()))
            .collect()
    };
    assert_eq!(
        ids(&scene("/scene/table")),
        BTreeSet::from(["table", "pedestal", "container"].map(String::from))
    );
    assert_eq!(
        ids(&scene("/scene/objects")),
        BTreeSet::from(["frame-0", "frame-1", "frame-2"].map(String::from))
    );
    assert_eq!(
        ids(&scene("/scene/hand")),
        BTreeSet::from(["hand".to_string()])
    );
    assert_eq!(
        scene("/scene/fields").entities.len(),
        5,
        "every field drawn"
    );
    assert!(got.contains_key("/tf"));
    drop(late);

    let (live, _) = served.finish();
    let out = neatfield(&[&S2L1[..7], &["--json"]].concat());
    assert!(out.status.success());
    let (plain, _) = without_wall_time(serde_json::from_slice(&out.stdout).expect("JSON"));
    assert_eq!(live, plain, "watching live changes nothing");
}

#[test]
fn a_slow_viewer_changes_neither_the_result_nor_the_wall_time() {
    let args = [&S2L1[..], &["4"]].concat();
    let unwatched = serve(&args).finish();
    let served = serve(&args);
    // Subscribes to everything, then reads nothing until the episode is over.
    let mut slow = Viewer::connect(&served.address, true);
    slow.pump(Duration::from_millis(300));
    let watched = served.finish();
    drop(slow);
    assert_eq!(watched.0, unwatched.0, "the same episode");
    let (a, b) = (watched.1, unwatched.1);
    assert!(
        (a - b).abs() <= 0.05 * b,
        "wall time {a:.3} s with a slow viewer, {b:.3} s without"
    );
}
