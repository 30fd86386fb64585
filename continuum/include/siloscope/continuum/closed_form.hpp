// Closed forms of docs/physics.md (Continuum models): the references the CVODE path is tested on.
#pragma once

namespace siloscope::continuum {

// Janssen with a top load: sigma_zz = rho g l (1 - e^{-h/l}) + sigma_top e^{-h/l};
// l = infinity gives the hydrostatic sigma_top + rho g h.
double janssen_closed_form(double h, double rho, double g, double l, double sigma_top = 0.0);

// Vanel-Clement as paper eq. 2 writes it: sigma_top + rho g h for h < a, below it
// rho g (a + l (1 - e^{-(h-a)/l})) + sigma_top e^{-(h-a)/l}. It solves
// d sigma/dh = rho g - (sigma - rho g a) / l below a: the zone's own weight is not screened
// (equivalently: a Janssen column standing on an unscreened layer of thickness a). It saturates
// at rho g (a + l).
double vanel_clement_closed_form(double h, double rho, double g, double l, double a,
                                 double sigma_top = 0.0);

// Vanel-Clement read as "Janssen again" below a: the Janssen equation d sigma/dh = rho g - sigma/l
// restarted from sigma(a) = sigma_top + rho g a, i.e. the zone is a top load on the column below:
// janssen_closed_form(h - a, rho, g, l, sigma_top + rho g a). It saturates at rho g l.
double vanel_clement_overload_closed_form(double h, double rho, double g, double l, double a,
                                          double sigma_top = 0.0);

// l = R / (2 f mu_w k); infinity when f mu_w k = 0.
double screening_length(double radius, double mu_w, double f, double k);

// M_sat = rho pi R^2 l.
double saturation_mass(double rho, double radius, double l);

// M_app = M_sat (1 - e^{-M_fill/M_sat}) + M_top e^{-M_fill/M_sat}, M_top = pi R^2 sigma_top / g
// the top load as a mass. M_sat = infinity gives M_fill + M_top.
double janssen_apparent_mass(double m_fill, double m_sat, double m_top = 0.0);

// Hydrostatic-zone versions, M_a = rho pi R^2 a the mass of the zone; both are M_fill + M_top for
// M_fill <= M_a. Beyond it, paper eq. 2 gives the Janssen form shifted by M_a:
// M_a + M_sat (1 - e^{-(M_fill - M_a)/M_sat}) + M_top e^{-(M_fill - M_a)/M_sat},
double vanel_clement_apparent_mass(double m_fill, double m_sat, double m_a, double m_top = 0.0);
// and the overload reading the Janssen form of the column below a under the load M_a + M_top:
// janssen_apparent_mass(M_fill - M_a, M_sat, M_a + M_top).
double vanel_clement_overload_apparent_mass(double m_fill, double m_sat, double m_a,
                                            double m_top = 0.0);

}  // namespace siloscope::continuum
