"""The detector against the simulator: detection rate and corner error in pixels."""
import numpy as np

from .metrics import latency_stats


def detection_rate(data):
    """Images with at least one landmark over images. The images are counted on the camera (image,
    camera_info or the simulator's ticks) when the bag holds it, else by the detector's messages
    (it publishes one for every image it receives)."""
    with_landmark = sum(1 for lms in data.detections.values() if lms)
    images = len(np.unique(data.image_stamps_ns)) if len(data.image_stamps_ns) else len(data.detections)
    return {
        "images": int(images),
        "images_counted_on": data.image_source if len(data.image_stamps_ns) else "detector's messages",
        "detector_frames": len(data.detections),
        "frames_with_landmark": with_landmark,
        "rate": with_landmark / images if images else None,
        "latency": latency_stats(data.detection_latency),
        "processing_ms_median": float(np.median(data.detector_processing_ms)) if data.detector_processing_ms else None,
        "image_latency": latency_stats(data.image_latency),
    }


def corner_errors(data):
    """Detected minus true raw corners (n, 2) over corners valid in both, matched by image stamp and
    landmark id; plus landmarks detected with no true counterpart (false) and true ones missed."""
    diffs, false_ids, missed = [], 0, 0
    for stamp, detected in data.detections.items():
        truth = data.gt_corners.get(stamp)
        if truth is None:
            continue
        ids = {lm.id for lm in detected}
        missed += sum(1 for lid, lm in truth.items() if lid not in ids and lm.valid.any())
        for lm in detected:
            true_lm = truth.get(lm.id)
            if true_lm is None or not true_lm.valid.any():
                false_ids += 1
                continue
            both = lm.valid & true_lm.valid
            diffs.append(lm.corners[both] - true_lm.corners[both])
    d = np.vstack(diffs) if diffs else np.zeros((0, 2))
    return d, false_ids, missed


def corner_stats(data):
    if not data.gt_corners or not data.detections:
        return {"n": 0, "note": "needs detector/landmarks and ground_truth/corners"}
    d, false_ids, missed = corner_errors(data)
    out = {"n": len(d), "false_landmarks": false_ids, "missed_landmarks": missed}
    if len(d):
        norm = np.linalg.norm(d, axis=1)
        out.update({
            "rms_px": float(np.sqrt(np.mean(norm ** 2))),             # per corner, Euclidean
            "rms_per_coordinate_px": float(np.sqrt(np.mean(d ** 2))),  # the sigma of a pixel coordinate
            "mean_px": float(np.mean(norm)),
            "median_px": float(np.median(norm)),
            "max_px": float(np.max(norm)),
            "bias_px": [float(v) for v in np.mean(d, axis=0)],
        })
    return out
