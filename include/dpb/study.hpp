#pragma once
/// \file
/// User studies with people (paper §8): the study, counterbalancing, the session state machine,
/// the questionnaire, the paper's conditions and a simulated participant. Needs what the
/// baselines need (Eigen, Boost.Math); no database or web code.

#include <dpb/study/conditions.hpp>
#include <dpb/study/counterbalance.hpp>
#include <dpb/study/learner.hpp>
#include <dpb/study/questionnaire.hpp>
#include <dpb/study/session.hpp>
#include <dpb/study/simulated_participant.hpp>
#include <dpb/study/study.hpp>
