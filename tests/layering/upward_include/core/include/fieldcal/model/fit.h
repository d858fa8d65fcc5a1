#pragma once
#include "fieldcal/select/chooser.h"
