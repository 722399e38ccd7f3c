//! Store tests of an asset's timeline, on SQLite and (when configured)
//! PostgreSQL: an upload of several duty cycles replays whole by its key,
//! an overlap is refused naming the duty cycle it overlaps, touching ends
//! are not an overlap, an upload without a start goes after the latest duty
//! cycle, and a replacing upload removes what it overlaps with its runs.

use super::tests::{asset, duty, stores};
use super::*;

fn segments(offsets: &[f64]) -> Vec<UploadSegment> {
    offsets
        .iter()
        .map(|&offset_s| UploadSegment {
            offset_s,
            duration_s: 1.0,
            channels_json: StoredChannels::json_of(&duty()).unwrap(),
        })
        .collect()
}

#[tokio::test]
async fn uploads_are_placed_on_the_assets_timeline() {
    for (store, _dir) in stores().await {
        let tenant = store.ensure_tenant(&format!("t-{}", new_id())).await.unwrap();
        let a = asset(&store, &tenant.id).await;
        let two = segments(&[0.0, 100.0]);
        let new = NewUpload {
            tenant: &tenant.id,
            asset: &a.id,
            start_s: Some(1.7e9),
            segments: &two,
            idempotency: Some(Idempotency {
                key: "k",
                body_sha256: "h",
            }),
            replace: false,
        };
        let first = store.accept_upload(&new).await.unwrap();
        assert!(first.created && first.replaced.is_empty());
        let starts: Vec<f64> = first.runs.iter().map(|r| r.start_s).collect();
        assert_eq!(starts, vec![1.7e9, 1.7e9 + 100.0]);
        let again = store.accept_upload(&new).await.unwrap();
        assert_eq!((again.created, &again.runs), (false, &first.runs));

        let one = segments(&[0.0]);
        let at = |start_s: Option<f64>| NewUpload {
            start_s,
            segments: &one,
            idempotency: None,
            ..new.clone()
        };
        let e = store.accept_upload(&at(Some(1.7e9 + 100.5))).await.unwrap_err();
        let StoreError::Overlap { existing_run, message } = e else {
            panic!("{e}")
        };
        assert_eq!(existing_run, first.runs[1].run_id);
        assert!(message.contains(&first.runs[1].duty_cycle_id), "{message}");
        let touching = store.accept_upload(&at(Some(1.7e9 + 101.0))).await.unwrap();
        assert_eq!(touching.runs[0].start_s, 1.7e9 + 101.0);
        let appended = store.accept_upload(&at(None)).await.unwrap();
        assert!(appended.runs[0].start_s >= 1.7e9 + 102.0, "{appended:?}");

        let replacing = NewUpload {
            replace: true,
            ..at(Some(1.7e9 + 0.5))
        };
        let replaced = crate::jobs::accept_upload(&store, &replacing).await.unwrap();
        assert_eq!(replaced.replaced, vec![first.runs[0].clone()]);
        assert_eq!(store.run_by_id(&first.runs[0].run_id).await.unwrap(), None);
        assert!(store.run_by_id(&first.runs[1].run_id).await.unwrap().is_some());
        let e = store.accept_upload(&replacing).await.unwrap_err();
        assert!(matches!(e, StoreError::Conflict(_)), "{e}");
    }
}
