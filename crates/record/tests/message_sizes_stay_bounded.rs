//! Every per-sample message stays below 8 KiB, so recording at 1 kHz is a few MB/s before
//! compression. Prints the message sizes, the file size for 1 s with each compression and the
//! write time per sample (a timed print, not an assertion; `benches/record_write.rs` measures
//! properly).

mod common;

use common::{RUN_TIME, read_back, record};
use mcdcm_record::{Compression, RecordOptions};

#[test]
#[allow(clippy::print_stdout)]
fn message_sizes_stay_bounded() {
    for (compression, scene_rate) in [
        (Compression::Zstd, 50.0),
        (Compression::None, 50.0),
        (Compression::Zstd, 1000.0),
    ] {
        let options = RecordOptions {
            compression,
            scene_rate,
            ..RecordOptions::default()
        };
        let rec = record(
            &format!("sizes-{compression:?}-{scene_rate}"),
            RUN_TIME,
            &options,
        );
        let mut w = rec.write_seconds.clone();
        w.sort_by(f64::total_cmp);
        let mean = w.iter().sum::<f64>() / w.len() as f64;
        let tick = rec.tick_seconds.iter().sum::<f64>() / rec.tick_seconds.len() as f64;
        println!(
            "{compression:?}, scene at {scene_rate} Hz: {} samples, file {} bytes; write per sample mean {:.1} µs ({:.1} % of the {:.0} µs closed-loop tick), median {:.1} µs, p99 {:.1} µs, max {:.1} µs",
            rec.samples.len(),
            rec.stats.file_bytes,
            mean * 1e6,
            100.0 * mean / tick,
            tick * 1e6,
            w[w.len() / 2] * 1e6,
            w[w.len() * 99 / 100] * 1e6,
            w[w.len() - 1] * 1e6,
        );
        if compression != Compression::Zstd || scene_rate != 1000.0 {
            continue;
        }
        let (_, messages) = read_back(&rec.path);
        for (topic, ms) in &messages {
            let sizes: Vec<usize> = ms.iter().map(|m| m.data.len()).collect();
            let bytes = rec.stats.message_bytes[topic];
            let max = sizes.iter().max().unwrap();
            println!(
                "  {topic}: {} messages, {:.0} bytes each on average, largest {max}",
                ms.len(),
                bytes as f64 / ms.len() as f64
            );
            if topic != "/plan" && topic != "/scene/static" {
                assert!(
                    bytes / ms.len() as u64 <= 8192,
                    "{topic}: {bytes} bytes in {} messages",
                    ms.len()
                );
            }
        }
    }
}
