"""Vision: HSV thresholds (``calib/vision.yaml``), their automatic tuning, and cube detection."""

from wsort.vision.annotate import annotate_image, write_annotated
from wsort.vision.autotune import AutoTuneReport, ColorReport, auto_tune
from wsort.vision.consistency import vision_problem
from wsort.vision.detect import Detection, DetectionReport, Rejection, detect, detect_all
from wsort.vision.detections_io import load_detections, save_detections
from wsort.vision.hues import canonical_hues
from wsort.vision.preview import preview_image, write_preview
from wsort.vision.roi import roi_from_frame
from wsort.vision.ros_import import RosImport, import_ros
from wsort.vision.thresholds import ColorRange, CubeShape, VisionConfig, default_vision, load_vision, save_vision

__all__ = [
    "AutoTuneReport",
    "ColorRange",
    "ColorReport",
    "CubeShape",
    "Detection",
    "DetectionReport",
    "Rejection",
    "RosImport",
    "VisionConfig",
    "annotate_image",
    "auto_tune",
    "canonical_hues",
    "default_vision",
    "detect",
    "detect_all",
    "import_ros",
    "load_detections",
    "load_vision",
    "preview_image",
    "roi_from_frame",
    "save_detections",
    "save_vision",
    "vision_problem",
    "write_annotated",
    "write_preview",
]
