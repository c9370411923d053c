//! `popup export --format mcap`: the ROS 2 `trajectory_msgs/msg/JointTrajectory`
//! as one CDR-encoded message in an MCAP file (<https://mcap.dev/spec>),
//! readable by the standard MCAP tools (`mcap`, Foxglove, the Python `mcap`
//! + `mcap-ros2-support` packages that `tests/cli_export_mcap.rs` reads it with).
//!
//! The file: magic, Header (profile `ros2`), Schema (`ros2msg` text of the
//! message and its dependencies), Channel (topic, `cdr`), one Message, Data
//! End, Footer, magic; no chunks and no summary section (both optional).
//! Deterministic: log and publish times are 0 (the trajectory's own
//! `time_from_start` carries the timing; the header stamp is 0, "start now").

use super::export_format::{ros_duration, Export};

/// The ROS 2 type name.
pub const TYPE_NAME: &str = "trajectory_msgs/msg/JointTrajectory";

/// The message definition in `ros2msg` form: the type, then every
/// dependency after a line of 80 `=` and `MSG: pkg/Type`.
pub const SCHEMA: &str = "std_msgs/Header header
string[] joint_names
trajectory_msgs/JointTrajectoryPoint[] points
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
================================================================================
MSG: trajectory_msgs/JointTrajectoryPoint
float64[] positions
float64[] velocities
float64[] accelerations
float64[] effort
builtin_interfaces/Duration time_from_start
================================================================================
MSG: builtin_interfaces/Duration
int32 sec
uint32 nanosec
";

const MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// Little-endian CDR (XCDR1, as ROS 2's rmw implementations write it):
/// primitives aligned to their size relative to the payload after the
/// 4-byte encapsulation header.
struct Cdr {
    buf: Vec<u8>,
}

impl Cdr {
    fn new() -> Self {
        // Encapsulation: CDR_LE, options 0.
        Cdr {
            buf: vec![0x00, 0x01, 0x00, 0x00],
        }
    }
    fn align(&mut self, n: usize) {
        while (self.buf.len() - 4) % n != 0 {
            self.buf.push(0);
        }
    }
    fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    fn f64s(&mut self, v: &[f64]) {
        self.u32(v.len() as u32);
        if !v.is_empty() {
            self.align(8);
        }
        for x in v {
            self.buf.extend_from_slice(&x.to_le_bytes());
        }
    }
    /// A string: length with the terminating NUL, bytes, NUL.
    fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }
}

/// The JointTrajectory message in CDR (joint side, SI units).
pub fn cdr_message(e: &Export) -> Vec<u8> {
    let mut c = Cdr::new();
    // header: stamp (sec, nanosec), frame_id
    c.i32(0);
    c.u32(0);
    c.string("");
    c.u32(e.joint_names.len() as u32);
    for n in e.joint_names {
        c.string(n);
    }
    let effort = e.rows.iter().all(|r| r.tau.is_some());
    c.u32(e.rows.len() as u32);
    for r in e.rows {
        c.f64s(&r.q);
        c.f64s(&r.qd);
        c.f64s(&r.qdd);
        match (&r.tau, effort) {
            (Some(t), true) => c.f64s(t),
            _ => c.f64s(&[]),
        }
        let (sec, nanosec) = ros_duration(r.t);
        c.i32(sec.clamp(i32::MIN as i64, i32::MAX as i64) as i32);
        c.u32(nanosec);
    }
    c.buf
}

/// MCAP record writer: opcode, u64 length, content.
struct Records {
    out: Vec<u8>,
}

fn put_str(b: &mut Vec<u8>, s: &str) {
    b.extend_from_slice(&(s.len() as u32).to_le_bytes());
    b.extend_from_slice(s.as_bytes());
}

/// A `Map<string, string>`: u32 byte length, then key/value strings.
fn put_map(b: &mut Vec<u8>, entries: &[(&str, &str)]) {
    let mut m = Vec::new();
    for (k, v) in entries {
        put_str(&mut m, k);
        put_str(&mut m, v);
    }
    b.extend_from_slice(&(m.len() as u32).to_le_bytes());
    b.extend_from_slice(&m);
}

impl Records {
    fn record(&mut self, op: u8, content: &[u8]) {
        self.out.push(op);
        self.out
            .extend_from_slice(&(content.len() as u64).to_le_bytes());
        self.out.extend_from_slice(content);
    }
}

/// The MCAP file: one JointTrajectory on `topic`; the channel's metadata
/// carries the plan's SHA-256 and its verification.
pub fn mcap(e: &Export, topic: &str) -> Vec<u8> {
    let mut w = Records {
        out: MAGIC.to_vec(),
    };
    // Header (0x01): profile, library.
    let mut h = Vec::new();
    put_str(&mut h, "ros2");
    put_str(&mut h, &format!("popup {}", env!("CARGO_PKG_VERSION")));
    w.record(0x01, &h);
    // Schema (0x03): id u16, name, encoding, data (u32 length + bytes).
    let mut s = Vec::new();
    s.extend_from_slice(&1u16.to_le_bytes());
    put_str(&mut s, TYPE_NAME);
    put_str(&mut s, "ros2msg");
    s.extend_from_slice(&(SCHEMA.len() as u32).to_le_bytes());
    s.extend_from_slice(SCHEMA.as_bytes());
    w.record(0x03, &s);
    // Channel (0x04): id u16, schema id u16, topic, message encoding, metadata.
    let verification = super::export_format::verification_line(e.gate);
    let mut c = Vec::new();
    c.extend_from_slice(&1u16.to_le_bytes());
    c.extend_from_slice(&1u16.to_le_bytes());
    put_str(&mut c, topic);
    put_str(&mut c, "cdr");
    put_map(
        &mut c,
        &[
            ("popup.plan", e.plan_name),
            ("popup.plan_sha256", &e.gate.plan_sha256),
            ("popup.verification", &verification),
        ],
    );
    w.record(0x04, &c);
    // Message (0x05): channel id u16, sequence u32, log time u64, publish time u64, data.
    let mut m = Vec::new();
    m.extend_from_slice(&1u16.to_le_bytes());
    m.extend_from_slice(&0u32.to_le_bytes());
    m.extend_from_slice(&0u64.to_le_bytes());
    m.extend_from_slice(&0u64.to_le_bytes());
    m.extend_from_slice(&cdr_message(e));
    w.record(0x05, &m);
    // Data End (0x0F): data section CRC (0: not computed).
    w.record(0x0F, &0u32.to_le_bytes());
    // Footer (0x02): summary start, summary offset start (0: none), summary CRC.
    let mut f = Vec::new();
    f.extend_from_slice(&0u64.to_le_bytes());
    f.extend_from_slice(&0u64.to_le_bytes());
    f.extend_from_slice(&0u32.to_le_bytes());
    w.record(0x02, &f);
    w.out.extend_from_slice(MAGIC);
    w.out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdr_aligns_doubles_to_eight_after_the_encapsulation_header() {
        let mut c = Cdr::new();
        c.string("ab"); // u32 3 + "ab\\0" -> 7 bytes of payload
        c.f64s(&[1.0]); // u32 at 8, then the double aligned to 16
        assert_eq!(&c.buf[..4], &[0, 1, 0, 0]);
        assert_eq!(&c.buf[4..8], &3u32.to_le_bytes());
        assert_eq!(&c.buf[8..11], b"ab\0");
        assert_eq!(&c.buf[12..16], &1u32.to_le_bytes());
        assert_eq!(&c.buf[20..28], &1.0f64.to_le_bytes());
        assert_eq!(c.buf.len(), 28);
    }
}
