#pragma once
// The field table: for every struct of the wire contract, the list of its fields.
//
// Field names are identical in idl/cooperrisk.idl, in the plain structs of this
// folder, in the Fast DDS generated accessors and in the Cyclone generated C
// structs. The bus adapters expand these lists into their conversion code, and
// msg/validate.cpp into its checks, so a field is named once here instead of once
// per adapter and direction. The round-trip tests compare whole structs with their
// defaulted operator==, so a field missing from a list fails them.
//
// Lists are in dependency order (a struct appears after the structs it contains).
// Usage: #define F(name) ...; COOPERRISK_FIELDS_Pose3(F)
//        #define S(Type, FIELDS) ...; COOPERRISK_FOR_EACH_STRUCT(S)

#define COOPERRISK_FIELDS_Pose3(F) F(x_m) F(y_m) F(z_m) F(roll_rad) F(pitch_rad) F(yaw_rad)
#define COOPERRISK_FIELDS_Box3(F) \
  F(x_m) F(y_m) F(z_m) F(length_m) F(width_m) F(height_m) F(yaw_rad)
#define COOPERRISK_FIELDS_AgentInfo(F) \
  F(agent_id) F(kind) F(stamp_ns) F(shared_pose) F(sensor_extrinsics) F(sensor_range_m)
#define COOPERRISK_FIELDS_Detection(F) \
  F(object_class) F(score) F(box) F(has_velocity) F(vx_mps) F(vy_mps)
#define COOPERRISK_FIELDS_DetectionFrame(F)                                        \
  F(agent_id) F(sequence_number) F(capture_stamp_ns) F(publish_stamp_ns) F(sensor_pose) \
  F(detections)
#define COOPERRISK_FIELDS_TrackState(F) \
  F(stamp_ns) F(x_m) F(y_m) F(yaw_rad) F(vx_mps) F(vy_mps)
#define COOPERRISK_FIELDS_TrackedObject(F) \
  F(track_id) F(object_class) F(score) F(box) F(vx_mps) F(vy_mps) F(ax_mps2) F(ay_mps2) \
  F(yaw_rate_radps) F(covariance) F(history)
#define COOPERRISK_FIELDS_FusedObjects(F) \
  F(ego_id) F(stamp_ns) F(capture_stamp_ns) F(ego_pose) F(perception_mode) F(agents_fused) \
  F(objects)
#define COOPERRISK_FIELDS_PredictedStep(F) \
  F(t_s) F(x_m) F(y_m) F(sigma_x_m) F(sigma_y_m) F(rho) F(heading_rad) F(speed_mps)
#define COOPERRISK_FIELDS_PredictedMode(F) F(weight) F(steps)
#define COOPERRISK_FIELDS_ObjectPrediction(F) F(track_id) F(object_class) F(modes)
#define COOPERRISK_FIELDS_PredictionSet(F) \
  F(ego_id) F(stamp_ns) F(capture_stamp_ns) F(ego_pose) F(joint_modes) F(predictor) F(objects)
#define COOPERRISK_FIELDS_RiskMap(F)                                                 \
  F(ego_id) F(stamp_ns) F(capture_stamp_ns) F(ego_pose) F(origin_x_m) F(origin_y_m)     \
  F(cell_size_m) F(cols) F(rows) F(step_times_s) F(encoding) F(scale) F(cells_f32) F(cells_u16)
#define COOPERRISK_FIELDS_PlanState(F) \
  F(t_s) F(s_m) F(v_mps) F(l_m) F(phi_rad) F(x_m) F(y_m) F(yaw_rad)
#define COOPERRISK_FIELDS_PlanControl(F) F(accel_mps2) F(steer_rad)
#define COOPERRISK_FIELDS_CostTerm(F) F(name) F(value)
#define COOPERRISK_FIELDS_Plan(F)                                                    \
  F(ego_id) F(stamp_ns) F(capture_stamp_ns) F(status) F(route) F(iterations)          \
  F(solve_time_s) F(states) F(controls) F(costs)
#define COOPERRISK_FIELDS_StageLatency(F) F(stage) F(latency_s)
#define COOPERRISK_FIELDS_Counter(F) F(name) F(value)
#define COOPERRISK_FIELDS_Status(F) \
  F(node_name) F(stamp_ns) F(health) F(detail) F(latencies) F(counters)
#define COOPERRISK_FIELDS_Clock(F) F(sim_time_ns) F(tick)
#define COOPERRISK_FIELDS_GroundTruthObject(F) \
  F(object_id) F(agent_id) F(object_class) F(box) F(vx_mps) F(vy_mps)
#define COOPERRISK_FIELDS_GroundTruth(F) F(stamp_ns) F(frame) F(objects)

#define COOPERRISK_FOR_EACH_STRUCT(S)                                              \
  S(Pose3, COOPERRISK_FIELDS_Pose3)                                                \
  S(Box3, COOPERRISK_FIELDS_Box3)                                                  \
  S(AgentInfo, COOPERRISK_FIELDS_AgentInfo)                                        \
  S(Detection, COOPERRISK_FIELDS_Detection)                                        \
  S(DetectionFrame, COOPERRISK_FIELDS_DetectionFrame)                              \
  S(TrackState, COOPERRISK_FIELDS_TrackState)                                      \
  S(TrackedObject, COOPERRISK_FIELDS_TrackedObject)                                \
  S(FusedObjects, COOPERRISK_FIELDS_FusedObjects)                                  \
  S(PredictedStep, COOPERRISK_FIELDS_PredictedStep)                                \
  S(PredictedMode, COOPERRISK_FIELDS_PredictedMode)                                \
  S(ObjectPrediction, COOPERRISK_FIELDS_ObjectPrediction)                          \
  S(PredictionSet, COOPERRISK_FIELDS_PredictionSet)                                \
  S(RiskMap, COOPERRISK_FIELDS_RiskMap)                                            \
  S(PlanState, COOPERRISK_FIELDS_PlanState)                                        \
  S(PlanControl, COOPERRISK_FIELDS_PlanControl)                                    \
  S(CostTerm, COOPERRISK_FIELDS_CostTerm)                                          \
  S(Plan, COOPERRISK_FIELDS_Plan)                                                  \
  S(StageLatency, COOPERRISK_FIELDS_StageLatency)                                  \
  S(Counter, COOPERRISK_FIELDS_Counter)                                            \
  S(Status, COOPERRISK_FIELDS_Status)                                              \
  S(Clock, COOPERRISK_FIELDS_Clock)                                                \
  S(GroundTruthObject, COOPERRISK_FIELDS_GroundTruthObject)                        \
  S(GroundTruth, COOPERRISK_FIELDS_GroundTruth)
